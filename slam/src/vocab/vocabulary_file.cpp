#include "slam/vocab/vocabulary_file.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

#include "data/fnv1a.h"
#include "slam/data/durable_file.h"

namespace slam {
namespace {

constexpr char kMagic[8] = {'K', 'P', 'N', 'V', 'O', 'C', 'A', 'B'};
constexpr std::size_t kChecksumOffset = 56;

void putU32(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void putU64(std::uint8_t* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t getU32(const std::uint8_t* p) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
    return v;
}
std::uint64_t getU64(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
    return v;
}

std::uint64_t checksumOf(const std::uint8_t* bytes, std::size_t size) {
    detail::Fnv1a64 h;
    h.update(bytes, kChecksumOffset);
    h.update(bytes + VocabularyFile::kHeaderSize, size - VocabularyFile::kHeaderSize);
    return h.value();
}

kpn::Error bad(const std::string& name, const std::string& what) {
    return kpn::Error(name + ": " + what);
}

}  // namespace

std::vector<std::uint8_t> VocabularyFile::serialise(const VocabularyData& data) {
    const std::size_t n = data.nodeCount();
    std::vector<std::uint8_t> out(kHeaderSize + data.description.size() + n * kNodeRecordSize, 0);
    std::uint32_t words = 0;
    std::vector<bool> hasChild(n, false);
    for (std::size_t i = 1; i < n; ++i)
        if (data.parents[i] < n) hasChild[data.parents[i]] = true;
    for (std::size_t i = 0; i < n; ++i) words += hasChild[i] ? 0 : 1;

    std::uint8_t* p = out.data();
    std::memcpy(p, kMagic, sizeof(kMagic));
    putU32(p + 8, kVersion);
    putU32(p + 12, static_cast<std::uint32_t>(kHeaderSize));
    putU32(p + 16, static_cast<std::uint32_t>(data.branching));
    putU32(p + 20, static_cast<std::uint32_t>(data.depth));
    putU32(p + 24, static_cast<std::uint32_t>(data.weighting));
    putU32(p + 28, static_cast<std::uint32_t>(data.scoring));
    putU32(p + 32, VocabularyData::kDescriptorBytes);
    putU32(p + 36, static_cast<std::uint32_t>(n));
    putU32(p + 40, words);
    putU32(p + 44, data.trainingImages);
    putU32(p + 48, static_cast<std::uint32_t>(data.description.size()));
    putU32(p + 52, 0);
    std::memcpy(p + kHeaderSize, data.description.data(), data.description.size());

    std::uint8_t* r = p + kHeaderSize + data.description.size();
    for (std::size_t i = 0; i < n; ++i, r += kNodeRecordSize) {
        putU32(r, data.parents[i]);
        std::memcpy(r + 4, &data.descriptors[i * VocabularyData::kDescriptorBytes],
                    VocabularyData::kDescriptorBytes);
        putU64(r + 4 + VocabularyData::kDescriptorBytes,
               std::bit_cast<std::uint64_t>(data.weights[i]));
    }
    putU64(p + kChecksumOffset, checksumOf(out.data(), out.size()));
    return out;
}

std::uint64_t VocabularyFile::checksum(const VocabularyData& data) {
    return getU64(serialise(data).data() + kChecksumOffset);
}

kpn::Result<VocabularyData> VocabularyFile::parse(const std::vector<std::uint8_t>& bytes,
                                                  const std::string& name,
                                                  VocabularyFileHeader* header) {
    if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
        return bad(name, "not a kpnslam vocabulary (expected magic \"KPNVOCAB\" at offset 0)");
    if (bytes.size() < kHeaderSize)
        return bad(name, "truncated: " + std::to_string(bytes.size()) +
                             " bytes, shorter than the " + std::to_string(kHeaderSize) +
                             "-byte header");
    const std::uint8_t* p = bytes.data();
    VocabularyFileHeader h;
    h.version = getU32(p + 8);
    if (h.version != kVersion)
        return bad(name, "format version " + std::to_string(h.version) +
                             " is not supported (this build reads version " +
                             std::to_string(kVersion) + ")");
    if (getU32(p + 12) != kHeaderSize)
        return bad(name, "header size " + std::to_string(getU32(p + 12)) + ", expected " +
                             std::to_string(kHeaderSize));
    h.branching = static_cast<int>(getU32(p + 16));
    h.depth = static_cast<int>(getU32(p + 20));
    h.weighting = getU32(p + 24);
    h.scoring = getU32(p + 28);
    h.descriptorBytes = getU32(p + 32);
    h.nodeCount = getU32(p + 36);
    h.wordCount = getU32(p + 40);
    h.trainingImages = getU32(p + 44);
    const std::uint32_t descriptionSize = getU32(p + 48);
    h.checksum = getU64(p + kChecksumOffset);
    if (header) *header = h;

    if (h.descriptorBytes != VocabularyData::kDescriptorBytes)
        return bad(name, "descriptor size " + std::to_string(h.descriptorBytes) +
                             " bytes, expected 32 (256-bit ORB)");
    if (h.weighting != static_cast<std::uint32_t>(Weighting::TfIdf))
        return bad(name, "unknown weighting id " + std::to_string(h.weighting) + " (0 = TF-IDF)");
    if (h.scoring != static_cast<std::uint32_t>(Scoring::L1))
        return bad(name, "unknown scoring id " + std::to_string(h.scoring) + " (0 = L1)");
    if (h.nodeCount == 0) return bad(name, "node count is 0; a vocabulary has at least a root");
    // Kept canonical, so that a loaded vocabulary re-serialises to the same
    // bytes and its id is the same however it was obtained.
    if (getU32(p + 52) != 0) return bad(name, "reserved header field at offset 52 is not 0");

    const std::uint64_t expected = static_cast<std::uint64_t>(kHeaderSize) + descriptionSize +
                                   static_cast<std::uint64_t>(h.nodeCount) * kNodeRecordSize;
    if (bytes.size() < expected)
        return bad(name, "truncated: " + std::to_string(bytes.size()) +
                             " bytes, the header announces " + std::to_string(expected) + " (" +
                             std::to_string(h.nodeCount) + " nodes)");
    if (bytes.size() > expected)
        return bad(name, std::to_string(bytes.size() - expected) +
                             " bytes of trailing data after the " + std::to_string(h.nodeCount) +
                             " nodes the header announces");
    const std::uint64_t actual = checksumOf(p, bytes.size());
    if (actual != h.checksum)
        return bad(name, "checksum mismatch (stored " + vocabularyIdString(h.checksum) +
                             ", computed " + vocabularyIdString(actual) + "): the file is corrupt");

    VocabularyData d;
    d.branching = h.branching;
    d.depth = h.depth;
    d.weighting = static_cast<Weighting>(h.weighting);
    d.scoring = static_cast<Scoring>(h.scoring);
    d.trainingImages = h.trainingImages;
    d.description.assign(reinterpret_cast<const char*>(p + kHeaderSize), descriptionSize);
    d.parents.resize(h.nodeCount);
    d.descriptors.resize(std::size_t{h.nodeCount} * VocabularyData::kDescriptorBytes);
    d.weights.resize(h.nodeCount);
    const std::uint8_t* r = p + kHeaderSize + descriptionSize;
    for (std::size_t i = 0; i < h.nodeCount; ++i, r += kNodeRecordSize) {
        d.parents[i] = getU32(r);
        std::memcpy(&d.descriptors[i * VocabularyData::kDescriptorBytes], r + 4,
                    VocabularyData::kDescriptorBytes);
        d.weights[i] = std::bit_cast<double>(getU64(r + 4 + VocabularyData::kDescriptorBytes));
    }
    std::vector<bool> hasChild(h.nodeCount, false);
    for (std::size_t i = 1; i < h.nodeCount; ++i)
        if (d.parents[i] < h.nodeCount) hasChild[d.parents[i]] = true;
    std::uint32_t leaves = 0;
    for (std::size_t i = 0; i < h.nodeCount; ++i) leaves += hasChild[i] ? 0 : 1;
    if (leaves != h.wordCount)
        return bad(name, "the header announces " + std::to_string(h.wordCount) +
                             " words but the tree has " + std::to_string(leaves) + " leaves");
    return d;
}

kpn::Result<VocabularyData> VocabularyFile::read(const std::string& path,
                                                 VocabularyFileHeader* header) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) return bad(path, std::string("cannot open: ") + std::strerror(errno));
    if (std::fseek(f.get(), 0, SEEK_END) != 0)
        return bad(path, "cannot seek (not a regular file?)");
    const long size = std::ftell(f.get());
    if (size < 0) return bad(path, "cannot determine the file size");
    std::rewind(f.get());
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    if (!bytes.empty() && std::fread(bytes.data(), 1, bytes.size(), f.get()) != bytes.size())
        return bad(path, std::string("read error: ") + std::strerror(errno));
    return parse(bytes, path, header);
}

kpn::Status VocabularyFile::write(const std::string& path, const VocabularyData& data) {
    const std::vector<std::uint8_t> bytes = serialise(data);
    // A crash or power cut never leaves a torn vocabulary where the daemon
    // expects a good one.
    return writeFileDurably(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string vocabularyIdString(std::uint64_t id) {
    char buf[17];
    std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(id));
    return buf;
}

}  // namespace slam
