#include "algo/photo/rectify.h"

#include "algo/photo/image_filters.h"
#include "io/image_io.h"
#include "model/error.h"

#include <cmath>
#include <filesystem>

namespace fenestra {
namespace {

double cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

}  // namespace

ImageRgb8 rectifyImage(const ImageRgb8& source, const std::array<Vec2, 4>& c, int width, int height) {
    if (source.empty()) throw InvalidArgumentError("rectify: the source image is empty");
    for (const Vec2& p : c)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw InvalidArgumentError("rectify: a corner is not a finite number");
    // A convex quadrilateral has all four turns with the same sign; anything else (three corners on
    // a line, crossed order) has no meaningful homography onto a rectangle.
    double sign = 0;
    for (int i = 0; i < 4; ++i) {
        const double z = cross(c[static_cast<std::size_t>(i)], c[static_cast<std::size_t>((i + 1) % 4)], c[static_cast<std::size_t>((i + 2) % 4)]);
        if (std::abs(z) < 1e-6) throw InvalidArgumentError("rectify: three corners lie on a line");
        if (sign != 0 && (z > 0) != (sign > 0)) throw InvalidArgumentError("rectify: the corners do not form a convex quadrilateral (order: top-left, top-right, bottom-right, bottom-left)");
        sign = z;
    }
    auto len = [](Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); };
    if (width <= 0) width = static_cast<int>(std::lround((len(c[0], c[1]) + len(c[3], c[2])) * 0.5));
    if (height <= 0) height = static_cast<int>(std::lround((len(c[0], c[3]) + len(c[1], c[2])) * 0.5));
    if (width < 2 || height < 2 || width > 16384 || height > 16384)
        throw InvalidArgumentError("rectify: output size " + std::to_string(width) + "x" + std::to_string(height) + " is out of range (2..16384)");
    const std::array<Vec2, 4> rectangle{Vec2{0, 0}, Vec2{double(width), 0}, Vec2{double(width), double(height)}, Vec2{0, double(height)}};
    return warpPerspective(source, perspectiveTransform(c, rectangle), width, height);
}

void registerRectifyAction(ActionRegistry& r, std::shared_ptr<ImageCache> images) {
    r.add({"rectify", "Rectify façade", "rectify corners=x0,y0,x1,y1,x2,y2,x3,y3 out=PATH [facade=F] [width=W] [height=H]",
           "Maps the clicked quadrilateral (TL, TR, BR, BL) of a perspective photo onto a rectangle by a homography and adds the result as a new façade.",
           "", OpCategory::None, [](const Session& s) { return !s.document().facades().empty(); },
           [images](Session& s, const ActionArgs& a) {
               const int fi = a.integerOr("facade", 0);
               if (fi < 0 || fi >= static_cast<int>(s.document().facades().size())) throw InvalidArgumentError("no façade " + std::to_string(fi));
               const Facade& f = s.document().facades()[static_cast<std::size_t>(fi)];
               const std::vector<double> v = a.numbers("corners");
               if (v.size() != 8) throw InvalidArgumentError("corners= needs 8 numbers (4 x,y pairs), got " + std::to_string(v.size()));
               const std::array<Vec2, 4> corners{Vec2{v[0], v[1]}, Vec2{v[2], v[3]}, Vec2{v[4], v[5]}, Vec2{v[6], v[7]}};
               const ImageRgb8 out = rectifyImage(*images->get(f.imagePath), corners, a.integerOr("width", 0), a.integerOr("height", 0));
               const std::string path = std::filesystem::absolute(a.filePath(a.string("out"))).lexically_normal().string();
               saveImage(path, out);
               Facade nf;
               nf.name = std::filesystem::path(path).stem().string();
               nf.imagePath = path;
               nf.imageWidth = out.width;
               nf.imageHeight = out.height;
               nf.metresPerUnit = f.metresPerUnit;
               s.setSelection({addFacade(s.undoStack(), nf)});
           }});
}

}  // namespace fenestra
