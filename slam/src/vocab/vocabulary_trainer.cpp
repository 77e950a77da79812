#include "slam/vocab/vocabulary_trainer.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>

#include "binary_descriptor.h"
#include "k_majority.h"
#include "kpn/log.h"

namespace slam {

using vocab_detail::Descriptor;

VocabularyTrainer::VocabularyTrainer(const VocabularyParams& params) : params_(params) {}

kpn::Result<Vocabulary> VocabularyTrainer::train(
    const std::vector<cv::Mat>& imageDescriptors) const {
    const VocabularyParams& p = params_;
    if (p.branching < 2 || p.branching > 64)
        return kpn::Error("vocabulary training: branching k = " + std::to_string(p.branching) +
                          ", expected 2..64");
    if (p.depth < 1 || p.depth > 8)
        return kpn::Error("vocabulary training: depth L = " + std::to_string(p.depth) +
                          ", expected 1..8");
    if (p.maxIterations < 1)
        return kpn::Error("vocabulary training: maxIterations = " +
                          std::to_string(p.maxIterations) + ", expected >= 1");

    std::vector<Descriptor> pool;
    std::uint32_t images = 0;
    for (std::size_t i = 0; i < imageDescriptors.size(); ++i) {
        const cv::Mat& m = imageDescriptors[i];
        if (m.empty()) continue;
        if (m.type() != CV_8UC1 || m.cols != VocabularyData::kDescriptorBytes)
            return kpn::Error("vocabulary training: descriptors of image " + std::to_string(i) +
                              " are " + std::to_string(m.rows) + " x " + std::to_string(m.cols) +
                              " of type " + std::to_string(m.type()) +
                              ", expected N x 32 CV_8U (ORB)");
        for (int r = 0; r < m.rows; ++r)
            pool.push_back(vocab_detail::loadDescriptor(m.ptr<std::uint8_t>(r)));
        ++images;
    }
    if (pool.empty())
        return kpn::Error("vocabulary training: no descriptors in any training image");
    if (pool.size() > 0xfffffff0u) return kpn::Error("vocabulary training: too many descriptors");
    KPN_LOG_INFO("vocab") << "training k=" << p.branching << " L=" << p.depth << " on "
                          << pool.size() << " descriptors from " << images << " images";

    VocabularyData data;
    data.branching = p.branching;
    data.depth = p.depth;
    data.trainingImages = images;
    data.description = p.description;
    data.parents.push_back(VocabularyData::kNoParent);
    data.descriptors.assign(VocabularyData::kDescriptorBytes, 0);
    data.weights.push_back(0.0);

    // Breadth-first: nodes are clustered in id order and their children are
    // appended, which yields the contiguous-children layout of the file.
    struct Pending {
        std::uint32_t node;
        int level;
        std::vector<std::uint32_t> members;
    };
    std::deque<Pending> queue;
    {
        std::vector<std::uint32_t> all(pool.size());
        for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
        queue.push_back({0, 0, std::move(all)});
    }
    const vocab_detail::KMajority kmajority(p.branching, p.maxIterations);
    SeededRandom random(p.seed);
    while (!queue.empty()) {
        Pending node = std::move(queue.front());
        queue.pop_front();
        if (node.level >= p.depth || node.members.size() <= 1) continue;
        std::vector<vocab_detail::Cluster> clusters = kmajority.cluster(pool, node.members, random);
        if (clusters.size() <= 1) continue;  // all members identical: a word
        for (vocab_detail::Cluster& c : clusters) {
            const auto id = static_cast<std::uint32_t>(data.parents.size());
            data.parents.push_back(node.node);
            data.descriptors.resize(data.descriptors.size() + VocabularyData::kDescriptorBytes);
            vocab_detail::storeDescriptor(
                c.centre, &data.descriptors[std::size_t{id} * VocabularyData::kDescriptorBytes]);
            data.weights.push_back(0.0);
            queue.push_back({id, node.level + 1, std::move(c.members)});
        }
    }

    // IDF from how many training images contain each word, with words found
    // by the same descent transform() uses (not the clustering's membership).
    auto tree = Vocabulary::create(data, "trained vocabulary");
    if (!tree) return tree.error();
    std::vector<std::uint32_t> imagesWithWord(tree->wordCount(), 0);
    std::vector<std::uint32_t> lastImage(tree->wordCount(), 0xffffffffu);
    std::uint32_t imageIndex = 0;
    for (const cv::Mat& m : imageDescriptors) {
        if (m.empty()) continue;
        for (int r = 0; r < m.rows; ++r) {
            const WordId w = tree->wordOf(m.ptr<std::uint8_t>(r));
            if (lastImage[w] != imageIndex) {
                lastImage[w] = imageIndex;
                ++imagesWithWord[w];
            }
        }
        ++imageIndex;
    }
    for (WordId w = 0; w < tree->wordCount(); ++w) {
        // A word no training image reaches is treated as seen once: as rare
        // as possible, but finite.
        const double n = std::max<std::uint32_t>(imagesWithWord[w], 1);
        data.weights[tree->nodeOfWord(w)] = std::log(static_cast<double>(images) / n);
    }
    auto vocabulary = Vocabulary::create(std::move(data), "trained vocabulary");
    if (vocabulary)
        KPN_LOG_INFO("vocab") << "trained " << vocabulary->nodeCount() << " nodes, "
                              << vocabulary->wordCount() << " words, id " << vocabulary->idString();
    return vocabulary;
}

}  // namespace slam
