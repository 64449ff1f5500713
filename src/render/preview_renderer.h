#pragma once
// The live 2.5-D preview (Musialski et al. 2012, Fig. 10 g): every leaf extruded by its depth with
// side walls, textured with the photo (algo/photo/facade_export.h's extrudeFacade, the geometry the OBJ
// export writes), lit by one light, seen by an OrbitCamera. The mesh of a façade is rebuilt only
// when the document revision changes, so a depth edit shows in the next frame.

#include "algo/image_cache.h"
#include "model/document.h"
#include "render/engine.h"

#include <map>

namespace fenestra::render {

class PreviewRenderer {
public:
    explicit PreviewRenderer(std::shared_ptr<ImageCache> images);

    /// Draws every façade into `view` (beginView first: it needs a depth buffer).
    void draw(const Document& doc, const OrbitCamera& camera, const ViewRect& view);
    /// Points the camera at the document's 3-D bounding box, seen slightly from the left and above,
    /// close enough that the box fills a view of `aspect` (width / height).
    static void frame(const Document& doc, OrbitCamera& camera, float aspect = 1.0f);
    std::size_t uploads() const { return m_cache.uploads(); }

private:
    ShaderProgram m_shader;
    std::shared_ptr<ImageCache> m_images;
    GpuCache m_cache;
    std::map<std::string, std::unique_ptr<Texture2D>> m_textures;
    std::map<std::string, bool> m_failed;
};

}  // namespace fenestra::render
