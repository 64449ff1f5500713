#pragma once
// Internal: the per-format readers and writers behind io/city_model_io.h. Each throws as
// city_model_io.h documents. Readers return geometries in world coordinates (Mesh::origin 0);
// readCityModel applies the model-wide global shift afterwards.

#include "model/city_model.h"

#include <string>
#include <vector>

namespace fenestra::io_detail {

CityModel readCityJsonModel(const std::string& path);
CityModel readCityJsonSeqModel(const std::string& path);
CityModel readCityGmlModel(const std::string& path);

void writeCityJsonModel(const CityModel& model, const std::string& path);
void writeCityJsonSeqModel(const CityModel& model, const std::string& path);
void writeCityGmlModel(const CityModel& model, const std::string& path, std::vector<std::string>* notes);
void writeGlbModel(const CityModel& model, const std::string& path);

/// Throws ParseError (with line and column) when `path` is not well-formed XML; IoError when it
/// cannot be opened. libxml2's streaming reader, no network. In the CityGML module only: the
/// CityGML readers call it before libcitygml, which leaks what it built when it gives up on
/// malformed XML (issue 15).
void checkWellFormedXml(const std::string& path);

/// The CityJSON 2.0 "lod" string of a lod given as number or string in a file ("2.2", "3").
std::string lodString(double lod);

}  // namespace fenestra::io_detail
