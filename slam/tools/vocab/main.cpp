// slam-vocab: trains and inspects bag-of-words vocabularies.
//
//   slam-vocab train --out FILE [--synthetic N] [--images DIR]... [--asl SEQ]...
//                    [--every N] [-k K] [-L L] [--features N] [--seed S]
//                    [--iterations N] [--width W --height H] [--description TEXT]
//   slam-vocab info FILE
//   slam-vocab sample SEED OUT.png [--width W --height H]
//
// Exit status: 0 success, 1 failure (message on stderr), 2 bad usage.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "kpn/log.h"
#include "slam/vocab/vocabulary.h"
#include "slam/vocab/vocabulary_file.h"
#include "slam/vocab/vocabulary_trainer.h"
#include "synthetic_image_generator.h"
#include "training_set.h"

namespace {

constexpr const char* kUsage =
    "usage:\n"
    "  slam-vocab train --out FILE [sources] [options]\n"
    "    sources (at least one, may repeat):\n"
    "      --synthetic N      N procedurally generated images (no licence strings attached)\n"
    "      --images DIR       every image file in DIR, sorted by name\n"
    "      --asl SEQ          the cam0 images of an ASL/EuRoC-layout sequence\n"
    "    options:\n"
    "      --every N          keep every Nth image of each folder/sequence (1)\n"
    "      -k K               branching factor (10)\n"
    "      -L L               depth (4)\n"
    "      --features N       ORB features per image (1000)\n"
    "      --seed S           seed of clustering and synthetic images (1)\n"
    "      --iterations N     k-majority iterations per node at most (25)\n"
    "      --width W --height H  synthetic image size (640 x 480)\n"
    "      --description TEXT stored in the file (default: a summary of the sources)\n"
    "  slam-vocab info FILE\n"
    "  slam-vocab sample SEED OUT.png [--width W --height H]\n"
    "      writes the procedural training image of SEED (what --synthetic uses)\n";

int usage(const std::string& why) {
    std::cerr << "slam-vocab: " << why << "\n" << kUsage;
    return 2;
}

bool parseInt(const std::string& s, long long lo, long long hi, long long& out) {
    try {
        std::size_t used = 0;
        const long long v = std::stoll(s, &used);
        if (used != s.size() || v < lo || v > hi) return false;
        out = v;
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

int train(const std::vector<std::string>& args) {
    slam::tools::TrainingSetOptions set;
    slam::VocabularyParams params;
    std::string out;
    bool describe = true;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (i + 1 >= args.size()) return usage("option " + a + " needs a value");
        const std::string& v = args[++i];
        long long n = 0;
        auto number = [&](long long lo, long long hi) {
            if (parseInt(v, lo, hi, n)) return true;
            usage(a + ": expected an integer in [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "], got '" + v + "'");
            return false;
        };
        if (a == "--out") {
            out = v;
        } else if (a == "--images") {
            set.imageFolders.push_back(v);
        } else if (a == "--asl") {
            set.aslSequences.push_back(v);
        } else if (a == "--synthetic") {
            if (!number(1, 1000000)) return 2;
            set.syntheticCount = static_cast<int>(n);
        } else if (a == "--every") {
            if (!number(1, 1000000)) return 2;
            set.every = static_cast<int>(n);
        } else if (a == "-k") {
            if (!number(2, 64)) return 2;
            params.branching = static_cast<int>(n);
        } else if (a == "-L") {
            if (!number(1, 8)) return 2;
            params.depth = static_cast<int>(n);
        } else if (a == "--features") {
            if (!number(10, 100000)) return 2;
            set.featuresPerImage = static_cast<int>(n);
        } else if (a == "--seed") {
            if (!number(0, (1LL << 62))) return 2;
            params.seed = static_cast<std::uint64_t>(n);
            set.seed = params.seed;
        } else if (a == "--iterations") {
            if (!number(1, 1000)) return 2;
            params.maxIterations = static_cast<int>(n);
        } else if (a == "--width") {
            if (!number(64, 8192)) return 2;
            set.syntheticWidth = static_cast<int>(n);
        } else if (a == "--height") {
            if (!number(64, 8192)) return 2;
            set.syntheticHeight = static_cast<int>(n);
        } else if (a == "--description") {
            params.description = v;
            describe = false;
        } else {
            return usage("unknown option " + a);
        }
    }
    if (out.empty()) return usage("train needs --out FILE");
    if (set.imageFolders.empty() && set.aslSequences.empty() && set.syntheticCount == 0)
        return usage("train needs a source: --synthetic, --images or --asl");

    const slam::tools::TrainingSet training(set);
    auto paths = training.imagePaths();
    if (!paths) {
        std::cerr << "slam-vocab: " << paths.error().message << "\n";
        return 1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto descriptors = training.descriptors();
    if (!descriptors) {
        std::cerr << "slam-vocab: " << descriptors.error().message << "\n";
        return 1;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (describe)
        params.description = "slam-vocab train k=" + std::to_string(params.branching) +
                             " L=" + std::to_string(params.depth) +
                             " seed=" + std::to_string(params.seed) + " on " +
                             training.summary(paths->size());
    auto vocabulary = slam::VocabularyTrainer(params).train(*descriptors);
    if (!vocabulary) {
        std::cerr << "slam-vocab: " << vocabulary.error().message << "\n";
        return 1;
    }
    const auto t2 = std::chrono::steady_clock::now();
    if (auto saved = vocabulary->save(out); !saved) {
        std::cerr << "slam-vocab: " << saved.error().message << "\n";
        return 1;
    }
    const auto seconds = [](auto d) { return std::chrono::duration<double>(d).count(); };
    std::cout << out << ": " << vocabulary->wordCount() << " words, " << vocabulary->nodeCount()
              << " nodes, id " << vocabulary->idString() << " (features " << seconds(t1 - t0)
              << " s, clustering " << seconds(t2 - t1) << " s)\n";
    return 0;
}

int info(const std::vector<std::string>& args) {
    if (args.size() != 1) return usage("info takes exactly one FILE");
    const auto t0 = std::chrono::steady_clock::now();
    auto vocabulary = slam::Vocabulary::load(args[0]);
    const auto t1 = std::chrono::steady_clock::now();
    if (!vocabulary) {
        std::cerr << "slam-vocab: " << vocabulary.error().message << "\n";
        return 1;
    }
    const slam::Vocabulary& v = *vocabulary;
    std::vector<std::size_t> perLevel(static_cast<std::size_t>(v.depth()) + 1, 0);
    std::vector<std::size_t> wordsPerLevel(perLevel.size(), 0);
    for (slam::NodeId n = 0; n < v.nodeCount(); ++n)
        ++perLevel[static_cast<std::size_t>(v.levelOf(n))];
    double minW = 1e300, maxW = 0.0;
    std::size_t zero = 0;
    for (slam::WordId w = 0; w < v.wordCount(); ++w) {
        ++wordsPerLevel[static_cast<std::size_t>(v.levelOf(v.nodeOfWord(w)))];
        const double weight = v.wordWeight(w);
        minW = std::min(minW, weight);
        maxW = std::max(maxW, weight);
        zero += weight == 0.0 ? 1 : 0;
    }
    std::cout << "file:            " << args[0] << "\n"
              << "id:              " << v.idString() << "\n"
              << "format version:  " << slam::VocabularyFile::kVersion << "\n"
              << "branching k:     " << v.branching() << "\n"
              << "depth L:         " << v.depth() << "\n"
              << "weighting:       TF-IDF\n"
              << "scoring:         L1\n"
              << "nodes:           " << v.nodeCount() << "\n"
              << "words:           " << v.wordCount() << "\n"
              << "training images: " << v.trainingImages() << "\n"
              << "word weights:    " << minW << " .. " << maxW << " (" << zero << " zero)\n"
              << "description:     " << v.description() << "\n"
              << "load time:       " << std::chrono::duration<double, std::milli>(t1 - t0).count()
              << " ms\n"
              << "nodes/words per level:";
    for (std::size_t l = 0; l < perLevel.size(); ++l)
        std::cout << " " << l << ":" << perLevel[l] << "/" << wordsPerLevel[l];
    std::cout << "\n";
    return 0;
}

int sample(const std::vector<std::string>& args) {
    if (args.size() != 2 && args.size() != 6)
        return usage("sample takes SEED OUT.png [--width W --height H]");
    long long seed = 0, width = 640, height = 480;
    if (!parseInt(args[0], 0, 1LL << 62, seed))
        return usage("sample: SEED must be an integer >= 0");
    if (args.size() == 6) {
        if (args[2] != "--width" || args[4] != "--height" || !parseInt(args[3], 64, 8192, width) ||
            !parseInt(args[5], 64, 8192, height))
            return usage("sample: expected --width W --height H with 64 <= W, H <= 8192");
    }
    const slam::tools::SyntheticImageGenerator generator(static_cast<int>(width),
                                                         static_cast<int>(height));
    // Training image i of `train --seed S` is the image of seed S + i.
    if (!cv::imwrite(args[1], generator.generate(static_cast<std::uint64_t>(seed)))) {
        std::cerr << "slam-vocab: " << args[1] << ": cannot write the image\n";
        return 1;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) return usage("missing command");
    const std::string command = args.front();
    args.erase(args.begin());
    if (command == "train") return train(args);
    if (command == "info") return info(args);
    if (command == "sample") return sample(args);
    if (command == "-h" || command == "--help") {
        std::cout << kUsage;
        return 0;
    }
    return usage("unknown command " + command);
}
