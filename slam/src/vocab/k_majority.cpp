#include "k_majority.h"

#include <algorithm>

namespace slam::vocab_detail {
namespace {

constexpr int kBits = 256;

void addBits(const Descriptor& d, std::uint32_t* counts, int sign) {
    for (int w = 0; w < 4; ++w) {
        const std::uint64_t x = d[static_cast<std::size_t>(w)];
        std::uint32_t* c = counts + 64 * w;
        // Written branch-free so the compiler vectorises it; sign is +1 / -1
        // in two's complement, which is what unsigned wrap-around gives.
        for (int b = 0; b < 64; ++b)
            c[b] += static_cast<std::uint32_t>(sign) * static_cast<std::uint32_t>((x >> b) & 1u);
    }
}

Descriptor majority(const std::uint32_t* counts, std::uint32_t size) {
    // Ties (exactly half the members set) give 0, as in DBoW2's FORB.
    Descriptor d{};
    for (int b = 0; b < kBits; ++b)
        if (2 * counts[b] > size)
            d[static_cast<std::size_t>(b / 64)] |= std::uint64_t{1} << (b % 64);
    return d;
}

std::vector<Cluster> distinctClusters(const std::vector<Descriptor>& pool,
                                      std::vector<std::uint32_t> members) {
    std::stable_sort(members.begin(), members.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return pool[a] < pool[b]; });
    std::vector<Cluster> clusters;
    for (std::uint32_t m : members) {
        if (clusters.empty() || clusters.back().centre != pool[m])
            clusters.push_back({pool[m], {}});
        clusters.back().members.push_back(m);
    }
    return clusters;
}

}  // namespace

std::vector<Descriptor> KMajority::seed(const std::vector<Descriptor>& pool,
                                        const std::vector<std::uint32_t>& members,
                                        SeededRandom& random) const {
    // k-means++ with squared Hamming distances: spread seeds converge faster
    // and to better trees than k uniform picks.
    const std::size_t n = members.size();
    std::vector<Descriptor> centres;
    centres.push_back(pool[members[random.below(n)]]);
    std::vector<std::uint64_t> minSq(n);
    for (std::size_t j = 0; j < n; ++j) {
        const auto d = static_cast<std::uint64_t>(hamming(pool[members[j]], centres[0]));
        minSq[j] = d * d;
    }
    while (static_cast<int>(centres.size()) < k_) {
        std::uint64_t total = 0;
        for (std::uint64_t v : minSq) total += v;
        if (total == 0) break;  // every descriptor equals a centre
        const std::uint64_t r = random.below(total);
        std::uint64_t acc = 0;
        std::size_t pick = 0;
        for (; pick < n; ++pick) {
            acc += minSq[pick];
            if (acc > r) break;
        }
        centres.push_back(pool[members[pick]]);
        for (std::size_t j = 0; j < n; ++j) {
            const auto d = static_cast<std::uint64_t>(hamming(pool[members[j]], centres.back()));
            minSq[j] = std::min(minSq[j], d * d);
        }
    }
    return centres;
}

std::vector<Cluster> KMajority::cluster(const std::vector<Descriptor>& pool,
                                        const std::vector<std::uint32_t>& members,
                                        SeededRandom& random) const {
    const std::size_t n = members.size();
    if (n <= static_cast<std::size_t>(k_)) return distinctClusters(pool, members);

    std::vector<Descriptor> centres = seed(pool, members, random);
    const std::size_t k = centres.size();
    if (k == 1) return distinctClusters(pool, members);

    // Per-cluster bit counts are updated only for members that changed
    // cluster, so later iterations cost little more than the assignment.
    std::vector<std::uint32_t> counts(k * kBits, 0), sizes(k, 0);
    constexpr std::uint32_t kUnassigned = 0xffffffffu;
    std::vector<std::uint32_t> assignment(n, kUnassigned);
    for (int iteration = 0; iteration < maxIterations_; ++iteration) {
        bool changed = false;
        for (std::size_t j = 0; j < n; ++j) {
            const Descriptor& d = pool[members[j]];
            std::uint32_t best = 0;
            int bestDistance = hamming(d, centres[0]);
            for (std::uint32_t c = 1; c < k; ++c) {
                const int dist = hamming(d, centres[c]);
                if (dist < bestDistance) {
                    bestDistance = dist;
                    best = c;
                }
            }
            if (best == assignment[j]) continue;
            changed = true;
            if (assignment[j] != kUnassigned) {
                addBits(d, &counts[assignment[j] * kBits], -1);
                --sizes[assignment[j]];
            }
            addBits(d, &counts[best * kBits], +1);
            ++sizes[best];
            assignment[j] = best;
        }
        if (!changed) break;
        // An emptied cluster keeps its centre; it may win members back.
        for (std::size_t c = 0; c < k; ++c)
            if (sizes[c] > 0) centres[c] = majority(&counts[c * kBits], sizes[c]);
    }

    std::vector<Cluster> clusters(k);
    for (std::size_t c = 0; c < k; ++c) clusters[c].centre = centres[c];
    for (std::size_t j = 0; j < n; ++j) clusters[assignment[j]].members.push_back(members[j]);
    std::erase_if(clusters, [](const Cluster& c) { return c.members.empty(); });
    return clusters;
}

}  // namespace slam::vocab_detail
