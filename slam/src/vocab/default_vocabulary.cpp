#include <cstdlib>
#include <filesystem>

#include "slam/vocab/vocabulary.h"

namespace slam {

std::string defaultVocabularyPath() {
    if (const char* env = std::getenv("KPNSLAM_VOCABULARY"); env && *env) return env;
    std::error_code ec;
    if (std::filesystem::exists(KPNSLAM_VOCAB_INSTALLED, ec)) return KPNSLAM_VOCAB_INSTALLED;
    return KPNSLAM_VOCAB_SOURCE;
}

}  // namespace slam
