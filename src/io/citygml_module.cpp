// The host side of the CityGML module (citygml_io.h): finds libfenestra_citygml.so and opens it
// on first use, so processes that never read CityGML never map libcitygml and its dependencies.

#include "io/citygml_io.h"

#include "model/error.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#ifndef FENESTRA_CITYGML_MODULE_BUILD_PATH
#define FENESTRA_CITYGML_MODULE_BUILD_PATH ""
#endif

namespace fenestra {
namespace {

constexpr const char* kModuleFile = "libfenestra_citygml.so";

struct LoadedModule {
    std::mutex mutex;
    const CityGmlModule* table = nullptr;
    std::string path;
};

LoadedModule& loaded() {
    static LoadedModule m;
    return m;
}

std::vector<std::string> candidatePaths() {
    if (const char* env = std::getenv("FENESTRA_CITYGML_MODULE"); env && *env) return {env};
    std::vector<std::string> out;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        out.push_back((exe.parent_path() / kModuleFile).string());
        out.push_back((exe.parent_path().parent_path() / "lib" / "fenestra" / kModuleFile).string());
    }
    const std::string built = FENESTRA_CITYGML_MODULE_BUILD_PATH;
    if (!built.empty()) out.push_back(built);
    return out;
}

}  // namespace

const CityGmlModule& cityGmlModule(const std::string& path) {
    LoadedModule& m = loaded();
    const std::lock_guard<std::mutex> lock(m.mutex);
    if (m.table) return *m.table;
    std::string tried;
    for (const std::string& candidate : candidatePaths()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(candidate, ec)) {
            tried += "\n  " + candidate + ": no such file";
            continue;
        }
        // RTLD_LOCAL: the module's copies of Fenestra's io/model code and libcitygml's symbols stay
        // out of the global namespace; RTLD_NOW: a missing dependency fails here, not mid-read.
        void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* err = dlerror();
            tried += "\n  " + candidate + ": " + (err ? err : "dlopen failed");
            continue;
        }
        using Entry = const CityGmlModule* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, "fenestra_citygml_module"));
        const CityGmlModule* table = entry ? entry() : nullptr;
        if (!table || table->abi != kCityGmlModuleAbi || table->size != sizeof(CityGmlModule)) {
            tried += "\n  " + candidate + ": " +
                     (table ? "module abi " + std::to_string(table->abi) + " (size " + std::to_string(table->size) +
                                  "), this program needs abi " + std::to_string(kCityGmlModuleAbi) + " (size " +
                                  std::to_string(sizeof(CityGmlModule)) + "); rebuild or reinstall it"
                           : std::string("no fenestra_citygml_module() entry point"));
            dlclose(handle);
            continue;
        }
        m.table = table;  // the handle stays open for the life of the process
        m.path = candidate;
        return *table;
    }
    throw UnsupportedError(path, std::string("CityGML support is not available: cannot load ") + kModuleFile +
                                     " (set FENESTRA_CITYGML_MODULE to its path); looked in:" + tried);
}

std::string loadedCityGmlModulePath() {
    LoadedModule& m = loaded();
    const std::lock_guard<std::mutex> lock(m.mutex);
    return m.path;
}

}  // namespace fenestra
