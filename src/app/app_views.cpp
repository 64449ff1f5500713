// The one place where the studio's views, panels and file openers are listed. Add a line per
// view; the first view is the primary (left) one, the others can be shown on the right.
#include "app/city_view.h"
#include "app/facade_view.h"
#include "app/preview_view.h"
#include "app/scan_view.h"
#include "app/sculpt_view.h"
#include "app/split_plot_panel.h"
#include "app/view.h"

namespace fenestra {

void registerStudioViews(StudioExtensions& ext) {
    ext.views.push_back([](Studio& s) { return std::make_unique<FacadeView>(s); });
    ext.views.push_back([](Studio& s) { return std::make_unique<PreviewView>(s); });
    // Further views (the scan viewer of issue 4) register here, one line each.
    registerScanViewer(ext);  // scan view, its panel, opener for clouds and meshes (app/scan_view.h)
    registerSplitPlotPanel(ext);  // "Split functions" tab: F(L_H), F(L_V) of a LiDAR façade, re-split (app/split_plot_panel.h)
    registerTemplateStudio(ext);  // sculpt view, Templates tab, .offc opener (app/sculpt_view.h)
    registerCityView(ext);  // City view + tab, opener of CityGML/CityJSON tiles put first (app/city_view.h)
}

}  // namespace fenestra
