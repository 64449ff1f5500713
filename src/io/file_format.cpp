#include "io/file_format.h"

#include "io/formats.h"
#include "io/io_detail.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <filesystem>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fenestra {

std::string lowerExtension(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (name.size() > 10 && name.ends_with(".city.json")) return "city.json";
    const auto dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0) return {};
    return name.substr(dot + 1);
}

FileKind detectFileKind(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == "xyz" || ext == "txt" || ext == "pts" || ext == "csv" || ext == "las" || ext == "laz" || ext == "pcd")
        return FileKind::PointCloud;
    if (ext == "obj" || ext == "off" || ext == "gml" || ext == "xml" || ext == "json" || ext == "city.json")
        return FileKind::Mesh;
    if (ext == "ply") return io_detail::plyHasFaces(path) ? FileKind::Mesh : FileKind::PointCloud;
    return FileKind::Unknown;
}

bool isCodedMeshFile(const std::string& path) { return lowerExtension(path) == "offc"; }

namespace io_detail {

MappedFile::MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        throw IoError(path, std::string("cannot stat: ") + std::strerror(err));
    }
    if (S_ISDIR(st.st_mode)) {
        ::close(fd);
        throw IoError(path, "is a directory");
    }
    m_size = static_cast<std::size_t>(st.st_size);
    if (m_size > 0) {
        void* p = ::mmap(nullptr, m_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p == MAP_FAILED) {
            const int err = errno;
            ::close(fd);
            throw IoError(path, std::string("cannot map: ") + std::strerror(err));
        }
        ::madvise(p, m_size, MADV_SEQUENTIAL);
        m_map = p;
        m_data = static_cast<const char*>(p);
    }
    ::close(fd);
}

MappedFile::~MappedFile() {
    if (m_map) ::munmap(m_map, m_size);
}

void adviseHugePages(const void* p, std::size_t bytes) {
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
    const auto b = reinterpret_cast<std::uintptr_t>(p);
    const std::uintptr_t a = (b + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t e = (b + bytes) & ~(kHuge - 1);
    if (e > a) ::madvise(reinterpret_cast<void*>(a), e - a, MADV_HUGEPAGE);
}

Role roleOfName(std::string_view name) {
    std::string n(name);
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return std::tolower(c); });
    if (n == "x") return Role::X;
    if (n == "y") return Role::Y;
    if (n == "z") return Role::Z;
    if (n == "nx" || n == "normal_x" || n == "normalx" || n == "scalar_nx") return Role::NX;
    if (n == "ny" || n == "normal_y" || n == "normaly" || n == "scalar_ny") return Role::NY;
    if (n == "nz" || n == "normal_z" || n == "normalz" || n == "scalar_nz") return Role::NZ;
    if (n == "red" || n == "r" || n == "diffuse_red") return Role::R;
    if (n == "green" || n == "g" || n == "diffuse_green") return Role::G;
    if (n == "blue" || n == "b" || n == "diffuse_blue") return Role::B;
    if (n == "intensity" || n == "scalar_intensity") return Role::Intensity;
    return Role::Scalar;
}

}  // namespace io_detail
}  // namespace fenestra
