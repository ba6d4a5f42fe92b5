# geometry: analytic surfaces, triangle meshes, (u, v, z) projection and lift, charts.
# CGAL and Embree stay private: public headers depend on Eigen only.
strata_add_module(geometry
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL embree TBB::tbb)
