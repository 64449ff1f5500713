#pragma once
// 2.5-D export of a modeled façade (Musialski et al. 2012, Fig. 10 g): every leaf becomes a
// rectangle at its (inherited) depth, joined to its neighbours by side walls where depths differ,
// textured with the photo; and the label map of the leaves' semantic classes.
//
// 3-D frame of the OBJ: metres (Facade::metresPerUnit), x to the right, y UP (image row 0 is the
// top of the façade), z towards the viewer (depth > 0 protrudes). For a LiDAR wall with a
// WallFrame the façade is placed in the scan's coordinates instead. One OBJ object per façade;
// the MTL references each façade's image relative to the OBJ's folder.

#include "model/document.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace fenestra {

struct ObjExportStats {
    std::size_t leaves = 0;
    std::size_t faces = 0;
    std::size_t vertices = 0;
};

/// One textured quad of the 2.5-D model: corners counter-clockwise as seen from the side it faces,
/// in the OBJ frame above (metres); uv in [0,1] with v up (OpenGL/OBJ convention, v = 1 - y/H).
struct TexturedQuad {
    glm::dvec3 p[4];
    double uv[4][2];
};

/// The 2.5-D extrusion of façade `facadeIndex`: per leaf a front quad at its effective depth,
/// then its exposed side walls — the geometry exportObj writes, in the same order. `leafCount`
/// (may be null) receives the number of leaves. Throws InvalidArgumentError for a bad index.
std::vector<TexturedQuad> extrudeFacade(const Document& doc, std::size_t facadeIndex, std::size_t* leafCount = nullptr);

/// Writes OUT.obj and OUT.mtl (beside it) atomically. Throws InvalidStateError for a document
/// without façades, IoError when a file cannot be written.
ObjExportStats exportObj(const Document& doc, const std::string& objPath);

/// Writes the same 2.5-D model as glTF 2.0 binary (io/textured_glb.h): one node per façade, its
/// quads as triangles with texcoords (glTF's: (0, 0) = the image's top-left, so pixel (px, py) of a
/// W×H photo is at (px / W, py / H)), textured with the façade's image embedded as a PNG. Photo
/// façades keep the OBJ frame above (already glTF's y up); LiDAR walls (WallFrame, z up) are turned
/// to y up, (x, y, z) → (x, z, −y), relative to a whole-metre offset near their centre recorded in
/// the scene's extras "fenestra_origin". A façade without an image is written untextured. Throws
/// InvalidStateError for a document without façades, what loadImage throws for an unreadable
/// image (naming it), IoError when the file cannot be written.
ObjExportStats exportGlb(const Document& doc, const std::string& glbPath);

/// exportObj or exportGlb by `path`'s extension (.obj, .glb; case-insensitive). Throws
/// UnsupportedError naming the path for any other extension, else what they throw.
ObjExportStats exportFacadeModel(const Document& doc, const std::string& path);

/// The label map of façade `facadeIndex`: an 8-bit single-channel PNG (image size) whose value at a
/// pixel is labelIndex() of the effective semantic class of the leaf covering the pixel centre
/// (0 = unset; the mapping is in docs/project-format.md). Throws InvalidArgumentError for a bad
/// index, IoError when the file cannot be written.
void exportLabelMap(const Document& doc, int facadeIndex, const std::string& pngPath);

}  // namespace fenestra
