#include "libcamera_source.h"

#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include <libcamera/libcamera.h>

#include "kpn/log.h"

namespace slamd {

namespace {

libcamera::PixelFormat pixelFormat(const std::string& name) {
    if (name == "R8") return libcamera::formats::R8;
    if (name == "YUV420") return libcamera::formats::YUV420;
    if (name == "NV12") return libcamera::formats::NV12;
    return {};
}

}  // namespace

LibcameraSource::LibcameraSource(const LibcameraConfig& config) : config_(config) {}

LibcameraSource::~LibcameraSource() { stop(); }

std::string LibcameraSource::describe() const {
    return "libcamera " + (config_.cameraId.empty() ? std::string("(first camera)") : config_.cameraId) +
           (format_.empty() ? "" : " " + format_ + " " + std::to_string(width_) + "x" + std::to_string(height_));
}

uint64_t LibcameraSource::droppedInMailbox() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
}

kpn::Status LibcameraSource::start() {
    teardown();  // a restart after the camera was removed begins with a fresh CameraManager
    {
        std::lock_guard<std::mutex> lock(mutex_);
        removed_ = hasFrame_ = false;
    }
    absent_ = false;
    for (const auto& f : config_.formats)
        if (!pixelFormat(f).isValid())
            return kpn::Error("libcamera: format '" + f + "' not supported (expected R8, YUV420 or NV12)");
    manager_ = std::make_unique<libcamera::CameraManager>();
    if (int r = manager_->start(); r < 0) {
        manager_.reset();
        return kpn::Error(std::string("libcamera: CameraManager::start failed: ") + std::strerror(-r));
    }
    const auto cams = manager_->cameras();
    if (cams.empty()) {
        teardown();
        absent_ = true;
        return kpn::Error("libcamera: no camera found");
    }
    camera_ = config_.cameraId.empty() ? cams.front() : manager_->get(config_.cameraId);
    if (!camera_) {
        std::string ids;
        for (const auto& c : cams) ids += (ids.empty() ? "" : ", ") + c->id();
        teardown();
        absent_ = true;
        return kpn::Error("libcamera: camera '" + config_.cameraId + "' not found (available: " +
                          (ids.empty() ? std::string("none") : ids) + ")");
    }
    if (camera_->acquire() < 0) {
        const std::string id = camera_->id();
        camera_.reset();
        teardown();
        return kpn::Error("libcamera: camera " + id + " is in use by another process");
    }
    auto cfg = camera_->generateConfiguration({libcamera::StreamRole::Viewfinder});
    if (!cfg || cfg->empty()) {
        teardown();
        return kpn::Error("libcamera: camera " + camera_->id() + " offers no viewfinder stream");
    }
    libcamera::StreamConfiguration& sc = cfg->at(0);
    bool found = false;
    for (const auto& f : config_.formats) {
        sc.pixelFormat = pixelFormat(f);
        sc.size = {static_cast<unsigned>(config_.width), static_cast<unsigned>(config_.height)};
        sc.bufferCount = static_cast<unsigned>(config_.buffers);
        if (cfg->validate() != libcamera::CameraConfiguration::Invalid && sc.pixelFormat == pixelFormat(f)) {
            format_ = f;
            found = true;
            break;
        }
    }
    if (!found) {
        teardown();
        return kpn::Error("libcamera: camera " + camera_->id() + " offers none of R8/YUV420/NV12");
    }
    if (int r = camera_->configure(cfg.get()); r < 0) {
        teardown();
        return kpn::Error(std::string("libcamera: configure failed: ") + std::strerror(-r));
    }
    stream_ = sc.stream();
    width_ = static_cast<int>(sc.size.width);
    height_ = static_cast<int>(sc.size.height);
    stride_ = static_cast<int>(sc.stride);
    allocator_ = std::make_unique<libcamera::FrameBufferAllocator>(camera_);
    if (allocator_->allocate(stream_) < 0) {
        teardown();
        return kpn::Error("libcamera: cannot allocate frame buffers");
    }
    for (const auto& buffer : allocator_->buffers(stream_)) {
        const auto& plane = buffer->planes()[0];
        const std::size_t len = plane.offset + plane.length;
        void* p = ::mmap(nullptr, len, PROT_READ, MAP_SHARED, plane.fd.get(), 0);
        if (p == MAP_FAILED) {
            const int e = errno;
            teardown();
            return kpn::Error(std::string("libcamera: mmap of a frame buffer failed: ") + std::strerror(e));
        }
        mapped_[buffer.get()] = {p, len, plane.offset};
        auto req = camera_->createRequest();
        if (!req || req->addBuffer(stream_, buffer.get()) < 0) {
            teardown();
            return kpn::Error("libcamera: cannot create a request");
        }
        requests_.push_back(std::move(req));
    }
    camera_->requestCompleted.connect(this, &LibcameraSource::onRequestCompleted);
    manager_->cameraRemoved.connect(this, &LibcameraSource::onCameraRemoved);
    if (camera_->start() < 0) {
        teardown();
        return kpn::Error("libcamera: camera start failed");
    }
    running_ = true;
    for (auto& r : requests_) camera_->queueRequest(r.get());
    KPN_LOG_INFO("libcamera") << describe() << ": streaming";
    return {};
}

void LibcameraSource::onRequestCompleted(libcamera::Request* request) {
    if (request->status() == libcamera::Request::RequestCancelled) return;
    libcamera::FrameBuffer* buffer = request->findBuffer(stream_);
    if (buffer && buffer->metadata().status == libcamera::FrameMetadata::FrameSuccess) {
        const Mapped& m = mapped_.at(buffer);
        const auto* y = static_cast<const uint8_t*>(m.base) + m.offset;
        cv::Mat gray(height_, width_, CV_8UC1);
        for (int r = 0; r < height_; ++r)
            std::memcpy(gray.ptr<uint8_t>(r), y + static_cast<std::size_t>(r) * static_cast<std::size_t>(stride_),
                        static_cast<std::size_t>(width_));
        std::lock_guard<std::mutex> lock(mutex_);
        if (hasFrame_) ++dropped_;
        mailbox_.gray = gray;
        mailbox_.timestamp = static_cast<double>(buffer->metadata().timestamp) * 1e-9;
        mailbox_.sequence = ++sequence_;
        hasFrame_ = true;
        cv_.notify_one();
    }
    if (running_) {
        request->reuse(libcamera::Request::ReuseBuffers);
        camera_->queueRequest(request);
    }
}

void LibcameraSource::onCameraRemoved(std::shared_ptr<libcamera::Camera> camera) {
    if (camera != camera_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    removed_ = true;
    cv_.notify_one();
}

ReadResult LibcameraSource::read(int timeoutMs) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!running_) return {ReadStatus::EndOfStream, {}, "not started"};
    cv_.wait_for(lock, std::chrono::milliseconds(timeoutMs), [&] { return hasFrame_ || removed_; });
    if (removed_) return {ReadStatus::Disconnected, {}, "camera removed"};
    if (!hasFrame_) return {ReadStatus::Timeout, {}, {}};
    hasFrame_ = false;
    ReadResult out;
    out.status = ReadStatus::Frame;
    out.frame = std::move(mailbox_);
    return out;
}

void LibcameraSource::teardown() {
    if (camera_) {
        if (running_) camera_->stop();
        running_ = false;
        camera_->requestCompleted.disconnect(this);
        requests_.clear();
        for (auto& [buf, m] : mapped_) ::munmap(m.base, m.length);
        mapped_.clear();
        if (allocator_ && stream_) allocator_->free(stream_);
        allocator_.reset();
        camera_->release();
        camera_.reset();
    }
    if (manager_) {
        manager_->cameraRemoved.disconnect(this);
        manager_->stop();
        manager_.reset();
    }
}

void LibcameraSource::stop() { teardown(); }

}  // namespace slamd
