#pragma once
// CityGML support is a separate shared module, libfenestra_citygml.so, opened with dlopen the first
// time a CityGML file is read. libcitygml pulls in xerces-c, GDAL's dependencies and GLU, which
// cost ~45 ms (and more on a loaded machine) at every process start; only a process that actually
// opens a .gml/.xml file pays that now (bench/bench_startup.cpp measures it).
//
// The boundary is one C function exported by the module, fenestra_citygml_module(), returning a
// table of plain function pointers (CityGmlModule below). Host code never calls libcitygml or the
// module's functions directly: it calls cityGmlModule(path).someFunction(...). The module is built
// from src/io/citygml_io.cpp (+ the io and model static libraries it needs, compiled position
// independent) by the CMake target fenestra_citygml; how to add a function: /work/coord/citygml_module.md
// and the comment on CityGmlModule.
//
// Where the module is looked for, first hit wins:
//   1. $FENESTRA_CITYGML_MODULE, when set (a file path; nothing else is tried then),
//   2. the running executable's directory (installed layout: next to fenestra and fenestra-cli),
//   3. <executable dir>/../lib/fenestra/,
//   4. the build tree's module path compiled in (so tests and benchmarks find it from anywhere).
//
// C++ exceptions (model/error.h) thrown inside the module reach the caller unchanged: the module
// and the host share libstdc++, and type_info compares by name across shared objects.

#include "io/mesh_io.h"
#include "model/city_model.h"

#include <cstdint>
#include <string>

namespace fenestra {

/// The module's function table. Append new members at the END only and bump kCityGmlModuleAbi; the
/// loader refuses a module whose abi differs (a stale libfenestra_citygml.so next to a newer
/// binary) with an UnsupportedError rather than calling through a wrong pointer.
struct CityGmlModule {
    std::uint32_t abi = 0;   ///< kCityGmlModuleAbi of the module's build
    std::uint32_t size = 0;  ///< sizeof(CityGmlModule) in the module's build

    /// Reads a CityGML 1.0/2.0 file as one mesh in the convention of io/mesh_io.h (readMesh calls
    /// this for .gml/.xml). Throws IoError, ParseError, UnsupportedError as readMesh documents.
    Mesh (*readMesh)(const std::string& path, MeshFileInfo& info) = nullptr;

    /// Reads a CityGML 1.0/2.0 file as a whole city model (io/city_model_io.h: readCityModel calls
    /// this for .gml/.xml), geometries in world coordinates. Throws as readCityModel documents.
    CityModel (*readModel)(const std::string& path) = nullptr;
};

inline constexpr std::uint32_t kCityGmlModuleAbi = 2;

/// The loaded module's table: dlopen on the first call (thread-safe), kept open for the life of the
/// process. Throws UnsupportedError naming `path` (the file the caller is about to read) when the
/// module cannot be found or loaded, or has another abi; the message says where it looked and why
/// each place failed.
const CityGmlModule& cityGmlModule(const std::string& path);

/// The file the module was loaded from; empty while it has not been loaded by this process.
std::string loadedCityGmlModulePath();

}  // namespace fenestra

/// The module's single export (defined in citygml_io.cpp, built into libfenestra_citygml.so only).
extern "C" const fenestra::CityGmlModule* fenestra_citygml_module();
