// The grid of the `paper` preset gives the paper's |P_a| on the shipped
// scenes (docs/PAPER.md, "Grid").
#include <gtest/gtest.h>

#include "tactex/exploration/object_estimate.hpp"
#include "tactex/exploration/source_model.hpp"
#include "tactex/scenes/scene.hpp"

namespace tactex::exploration {
namespace {

// Paper Fig. 5's |P_a| on the estimated boxes of the shipped scenes (what the
// CLI builds: EstimateFromObject, EstimateFromMeshFile). Over the box alone no
// spacing gives them (the r = 4 cm, l = 4 cm cylinder's 4 cm axis would need
// as many points as its 8 cm ones: round(0.04 / s) = round(0.08 / s) = 2 has
// no solution); over the box grown by 2 cm on each side, spacings 4.81-5.17
// cm give all six.
TEST(SourceField, GridCountsReproduceThePaper) {
  FieldParams paper;
  paper.grid_spacing = 0.05;
  paper.grid_margin = 0.02;
  int scenes = 0;
  for (const std::string& name : scenes::ListScenes()) {
    const scenes::Scene s = scenes::LoadScene(name);
    if (s.paper_attractive == 0) continue;
    const ObjectEstimate est = s.object.kind == hal::ObjectSpec::Kind::kMesh ? EstimateFromMeshFile(s.object)
                                                                             : EstimateFromObject(s.object);
    EXPECT_EQ(SourceField(paper, est).attractive_initial(), s.paper_attractive) << name;
    ++scenes;
    if (name != "cylinder_r40_l40_close_vertical") continue;
    for (double spacing = 0.005; spacing <= 0.1; spacing += 0.0005) {
      FieldParams box;  // no margin
      box.grid_spacing = spacing;
      EXPECT_NE(SourceField(box, est).attractive_initial(), 27) << spacing;
    }
  }
  EXPECT_EQ(scenes, 9);
  // the default 2 cm grid: 6^3 on the r = 5 cm sphere's box
  EXPECT_EQ(SourceField(FieldParams{}, [] { ObjectEstimate e; e.extents = Eigen::Vector3d::Constant(0.1); return e; }()).attractive_initial(), 216);
}

}  // namespace
}  // namespace tactex::exploration
