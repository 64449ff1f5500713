#include "algo/image_cache.h"

#include "io/image_io.h"
#include "model/error.h"

namespace fenestra {

std::shared_ptr<const ImageRgb8> ImageCache::get(const std::string& path) {
    std::error_code ec;
    const auto mtime = std::filesystem::last_write_time(path, ec);
    if (ec) throw IoError(path, "image file not found");
    auto it = m_entries.find(path);
    if (it != m_entries.end() && it->second.mtime == mtime) return it->second.image;
    auto image = std::make_shared<const ImageRgb8>(loadImage(path));
    m_entries[path] = {mtime, image};
    return image;
}

}  // namespace fenestra
