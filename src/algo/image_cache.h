#pragma once
// Decoded façade images, loaded once per path and reloaded when the file changes on disk.

#include "model/image.h"

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace fenestra {

class ImageCache {
public:
    /// Throws like loadImage (IoError, ParseError).
    std::shared_ptr<const ImageRgb8> get(const std::string& path);
    void clear() { m_entries.clear(); }

private:
    struct Entry {
        std::filesystem::file_time_type mtime;
        std::shared_ptr<const ImageRgb8> image;
    };
    std::map<std::string, Entry> m_entries;
};

}  // namespace fenestra
