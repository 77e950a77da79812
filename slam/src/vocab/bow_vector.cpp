#include "slam/vocab/bow_vector.h"

#include <algorithm>
#include <cmath>

namespace slam {

BowVector BowVector::fromContributions(std::vector<BowEntry> contributions) {
    // Stable sort keeps the input order among equal words, so the sums below
    // are formed in a fixed order.
    std::stable_sort(contributions.begin(), contributions.end(),
                     [](const BowEntry& a, const BowEntry& b) { return a.word < b.word; });
    BowVector v;
    double total = 0.0;
    for (const BowEntry& c : contributions) {
        if (!(c.weight > 0.0)) continue;
        if (!v.entries_.empty() && v.entries_.back().word == c.word)
            v.entries_.back().weight += c.weight;
        else
            v.entries_.push_back(c);
        total += c.weight;
    }
    if (total > 0.0)
        for (BowEntry& e : v.entries_) e.weight /= total;
    return v;
}

double BowVector::weight(WordId word) const {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), word,
                               [](const BowEntry& e, WordId w) { return e.word < w; });
    return it != entries_.end() && it->word == word ? it->weight : 0.0;
}

double l1Score(const BowVector& a, const BowVector& b) {
    // Over the common words |x - y| - |x| - |y|; with both vectors summing to
    // one, 1 - 0.5 * |a - b|_1 equals -0.5 times that sum.
    double sum = 0.0;
    auto ia = a.begin(), ib = b.begin();
    while (ia != a.end() && ib != b.end()) {
        if (ia->word < ib->word) {
            ++ia;
        } else if (ib->word < ia->word) {
            ++ib;
        } else {
            sum += std::fabs(ia->weight - ib->weight) - ia->weight - ib->weight;
            ++ia;
            ++ib;
        }
    }
    return std::clamp(-0.5 * sum, 0.0, 1.0);
}

}  // namespace slam
