// Fuzz target: what slamd takes from a camera and its power profiles file.
// First byte 0-2: a driver buffer to the pixel conversions (GREY, YUYV,
// MJPEG) with width, height and bytesperline from the next six bytes
// (uint16 each), as a V4L2 driver reports them; the buffer may be shorter
// or longer than they imply. First byte 3: the rest is a profiles file
// (loadProfiles()). Oracle: a conversion gives a width x height gray image
// that owns its pixels, or an error; a profiles file loads or is refused
// with an error naming it.

#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "pixel_convert.h"
#include "profile_set.h"

namespace {

int u16(const std::uint8_t* p) { return p[0] | (p[1] << 8); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const int kind = data[0] % 4;
    if (kind == 3) {
        const InputFile file(data + 1, size - 1, ".yaml");
        auto profiles = slamd::loadProfiles(file.path());
        if (!refusedNaming(profiles, file.path()))
            (void)profiles->bySpeed(), (void)profiles->mostFrugal(), (void)profiles->allCpus();
        return 0;
    }
    if (size < 7) return 0;
    // Up to 4095 x 4095: large enough for every sensor, small enough to run fast.
    const int width = u16(data + 1) % 4096, height = u16(data + 3) % 4096, stride = u16(data + 5);
    const std::uint8_t* buffer = data + 7;
    const std::size_t bytes = size - 7;
    kpn::Result<cv::Mat> gray = kind == 0   ? slamd::grayFromGrey(buffer, bytes, width, height, stride)
                                : kind == 1 ? slamd::grayFromYuyv(buffer, bytes, width, height, stride)
                                            : slamd::grayFromMjpeg(buffer, bytes, width, height);
    if (!gray) {
        FUZZ_CHECK(!gray.error().message.empty(), "an error without a message");
        return 0;
    }
    FUZZ_CHECK(gray->cols == width && gray->rows == height && gray->type() == CV_8UC1,
               "an image of another size or type than the driver reported");
    FUZZ_CHECK(gray->empty() || gray->datastart < buffer || gray->datastart >= buffer + bytes,
               "an image that borrows the driver's buffer");
    return 0;
}
