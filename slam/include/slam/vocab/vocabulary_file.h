#pragma once
// Binary vocabulary file, format version 1, little-endian throughout:
//
//   off size  field
//     0    8  magic "KPNVOCAB"
//     8    4  format version (1)
//    12    4  header size in bytes (64)
//    16    4  branching k
//    20    4  depth L
//    24    4  weighting id (slam::Weighting)
//    28    4  scoring id (slam::Scoring)
//    32    4  descriptor bytes (32)
//    36    4  node count
//    40    4  word count
//    44    4  training image count
//    48    4  description length in bytes
//    52    4  reserved, 0
//    56    8  FNV-1a 64 of every byte of the file except these 8
//    64       description (UTF-8, no terminator)
//     …       node records in breadth-first order, 44 bytes each:
//             u32 parent (0xffffffff for the root), u8[32] descriptor,
//             f64 weight (IDF on words, 0 on inner nodes)
//
// The checksum doubles as the vocabulary's identity: a saved map records it
// and refuses to be used with another vocabulary. Reading is one read() of
// the whole file plus a parse; every failure names the file and what is wrong.

#include <cstdint>
#include <string>
#include <vector>

#include "kpn/result.h"
#include "slam/vocab/vocabulary_data.h"

namespace slam {

struct VocabularyFileHeader {
    std::uint32_t version = 0;
    int branching = 0;
    int depth = 0;
    std::uint32_t weighting = 0;
    std::uint32_t scoring = 0;
    std::uint32_t descriptorBytes = 0;
    std::uint32_t nodeCount = 0;
    std::uint32_t wordCount = 0;
    std::uint32_t trainingImages = 0;
    std::uint64_t checksum = 0;
};

class VocabularyFile {
public:
    static constexpr std::uint32_t kVersion = 1;
    static constexpr std::size_t kHeaderSize = 64;
    static constexpr std::size_t kNodeRecordSize = 4 + VocabularyData::kDescriptorBytes + 8;

    // The exact bytes the file holds for this content (checksum filled in).
    static std::vector<std::uint8_t> serialise(const VocabularyData& data);

    // Parses and checks a whole file image; `name` is used in error messages.
    // Checks the header and the checksum only; tree structure is checked by
    // Vocabulary::create().
    static kpn::Result<VocabularyData> parse(const std::vector<std::uint8_t>& bytes,
                                             const std::string& name,
                                             VocabularyFileHeader* header = nullptr);

    static kpn::Result<VocabularyData> read(const std::string& path,
                                            VocabularyFileHeader* header = nullptr);
    static kpn::Status write(const std::string& path, const VocabularyData& data);

    // The identity a file holding `data` carries (its checksum).
    static std::uint64_t checksum(const VocabularyData& data);
};

// 16 lowercase hex digits, as `slam-vocab info` and saved maps show it.
std::string vocabularyIdString(std::uint64_t id);

}  // namespace slam
