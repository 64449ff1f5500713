// fenestra-cli export PROJECT [--out OUT.obj|OUT.glb] [--obj OUT.obj] [--labels OUT.png]: the 2.5-D
// model (format by --out's extension) and the label map.

#include "algo/photo/facade_export.h"
#include "cli/cli_command.h"
#include "model/error.h"
#include "model/project_file.h"

#include <iostream>

namespace fenestra::cli {
namespace {

struct ExportOptions {
    std::string project;
    std::string obj;
    std::string out;
    std::string labels;
    int facade = 0;
};

int run(const ExportOptions& o) {
    if (o.obj.empty() && o.out.empty() && o.labels.empty()) throw InvalidArgumentError("nothing to export: give --out, --obj and/or --labels");
    const auto doc = loadProject(o.project);
    if (!o.obj.empty()) {
        const ObjExportStats st = exportObj(*doc, o.obj);
        std::cout << "wrote " << o.obj << " (" << st.leaves << " leaves, " << st.faces << " faces) and its .mtl\n";
    }
    if (!o.out.empty()) {
        const ObjExportStats st = exportFacadeModel(*doc, o.out);
        std::cout << "wrote " << o.out << " (" << st.leaves << " leaves, " << st.faces << " faces, " << st.vertices << " vertices)\n";
    }
    if (!o.labels.empty()) {
        exportLabelMap(*doc, o.facade, o.labels);
        std::cout << "wrote " << o.labels << " (label map of façade " << o.facade << ")\n";
    }
    return 0;
}

RunFunction setup(CLI::App& sub) {
    auto o = std::make_shared<ExportOptions>();
    sub.add_option("project", o->project, "Project file")->required();
    sub.add_option("--obj", o->obj, "2.5-D OBJ (+ MTL beside it): leaves extruded by depth, textured with the photo");
    sub.add_option("--out", o->out, "2.5-D model by extension: .obj (+ MTL) or .glb (glTF binary, the photo embedded as its texture)");
    sub.add_option("--labels", o->labels, "Label map PNG: per-pixel semantic class index of the leaves");
    sub.add_option("--facade", o->facade, "Façade index for --labels (default 0)");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"export", "Export a project as a 2.5-D OBJ and/or a label map", &setup};

}  // namespace
}  // namespace fenestra::cli
