// fenestra-cli export PROJECT --obj OUT.obj --labels OUT.png: the 2.5-D model and the label map.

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
    std::string labels;
    int facade = 0;
};

int run(const ExportOptions& o) {
    if (o.obj.empty() && o.labels.empty()) throw InvalidArgumentError("nothing to export: give --obj and/or --labels");
    const auto doc = loadProject(o.project);
    if (!o.obj.empty()) {
        const ObjExportStats st = exportObj(*doc, o.obj);
        std::cout << "wrote " << o.obj << " (" << st.leaves << " leaves, " << st.faces << " faces) and its .mtl\n";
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
    sub.add_option("--labels", o->labels, "Label map PNG: per-pixel semantic class index of the leaves");
    sub.add_option("--facade", o->facade, "Façade index for --labels (default 0)");
    return [o] { return run(*o); };
}

const CliCommandRegistrar reg{"export", "Export a project as a 2.5-D OBJ and/or a label map", &setup};

}  // namespace
}  // namespace fenestra::cli
