// make_object: every SPEC form, and errors that name what was wrong.
#include <gtest/gtest.h>

#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/error.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/object.hpp"

namespace strata {
namespace {

std::string error_of(const std::string& spec) {
  try {
    make_object(spec);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ObjectSpec, AnalyticForms) {
  EXPECT_NE(dynamic_cast<Egg*>(make_object("egg").get()), nullptr);
  EXPECT_NE(dynamic_cast<Peanut*>(make_object("peanut").get()), nullptr);
  auto unit = make_object("sphere");
  ASSERT_NE(dynamic_cast<Sphere*>(unit.get()), nullptr);
  EXPECT_EQ(dynamic_cast<Sphere*>(unit.get())->radius(), 1);
  auto big = make_object("sphere:2.5");
  ASSERT_NE(dynamic_cast<Sphere*>(big.get()), nullptr);
  EXPECT_EQ(dynamic_cast<Sphere*>(big.get())->radius(), 2.5);
  auto e = make_object("ellipsoid:1,2,3e-1");
  ASSERT_NE(dynamic_cast<Ellipsoid*>(e.get()), nullptr);
  EXPECT_NEAR(e->bounds().hi.x(), 1, 1e-9);
  EXPECT_NEAR(e->bounds().hi.y(), 2, 1e-9);
  EXPECT_NEAR(e->bounds().hi.z(), 0.3, 1e-9);
}

TEST(ObjectSpec, MeshPath) {
  const std::string path = std::string(STRATA_MESH_DIR) + "/ellipsoid.off";
  auto obj = make_object(path);
  auto* mesh = dynamic_cast<MeshObject*>(obj.get());
  ASSERT_NE(mesh, nullptr);
  EXPECT_EQ(mesh->mesh().faces.size(), 320u);
  EXPECT_TRUE(mesh->has_chart());
}

TEST(ObjectSpec, ChartSourceByName) {
  const std::string path = std::string(STRATA_MESH_DIR) + "/ellipsoid.off";  // star-shaped: radial by default
  auto none = make_object(path, "none");
  ASSERT_NE(dynamic_cast<MeshObject*>(none.get()), nullptr);
  EXPECT_FALSE(dynamic_cast<MeshObject*>(none.get())->has_chart());
  EXPECT_FALSE(none->project({2, 0, 0}).has_uv);
  auto radial = make_object(path, "radial");
  EXPECT_TRUE(dynamic_cast<MeshObject*>(radial.get())->has_chart());
  EXPECT_TRUE(radial->project({2, 0, 0}).has_uv);
  // Analytic surfaces have their own chart: only "auto" is accepted; unknown names are refused.
  EXPECT_NE(dynamic_cast<Egg*>(make_object("egg", "auto").get()), nullptr);
  try {
    make_object("egg", "none");
    ADD_FAILURE() << "egg with chart none was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("applies to meshes only"), std::string::npos) << e.what();
  }
  auto atlas = make_object(path, "atlas");
  EXPECT_GT(atlas->chart_count(), 1);
  EXPECT_GE(atlas->project({2, 0, 0}).coords.chart, 0);
  EXPECT_THROW(make_object(path, "atlases"), Error);
}

TEST(ObjectSpec, ErrorsNameTheProblem) {
  EXPECT_EQ(error_of("cube"),
            "unknown object 'cube': expected egg, sphere, sphere:R, ellipsoid:A,B,C, peanut, or the path of an "
            "existing mesh file (.off, .obj, .ply, .stl)");
  EXPECT_NE(error_of("").find("unknown object ''"), std::string::npos);
  EXPECT_NE(error_of("sphere:abc").find("'abc' is not a positive finite number (expected the radius R)"),
            std::string::npos);
  EXPECT_NE(error_of("sphere:-1").find("'-1'"), std::string::npos);
  EXPECT_NE(error_of("sphere:0").find("'0'"), std::string::npos);
  EXPECT_NE(error_of("sphere:inf").find("'inf'"), std::string::npos);
  EXPECT_NE(error_of("sphere:nan").find("'nan'"), std::string::npos);
  EXPECT_NE(error_of("sphere:1x").find("'1x'"), std::string::npos);
  EXPECT_NE(error_of("sphere:").find("''"), std::string::npos);
  EXPECT_NE(error_of("sphere:1,2").find("expected 1 number (the radius R), got 2"), std::string::npos);
  EXPECT_NE(error_of("ellipsoid:1,2").find("expected 3 numbers (the semi-axes A,B,C), got 2"), std::string::npos);
  EXPECT_NE(error_of("ellipsoid:1,x,3").find("'x'"), std::string::npos);
  EXPECT_NE(error_of("ellipsoid").find("ellipsoid:A,B,C"), std::string::npos);
  EXPECT_NE(error_of("egg:2").find("egg takes no parameters"), std::string::npos);
  EXPECT_EQ(error_of("/no/such/dir/thing.off"), "object '/no/such/dir/thing.off': mesh file not found");
}

}  // namespace
}  // namespace strata
