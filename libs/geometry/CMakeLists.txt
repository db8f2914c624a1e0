# Geometry: the triangle mesh, repair, validation and spatial queries (CGAL).
# CGAL-heavy code stays in few translation units (validation.cpp, aabb_tree.cpp) to keep
# the build within CI's budget.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
file(GLOB MSK_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(msk_geometry ${MSK_GEOMETRY_SOURCES})
add_library(msk::geometry ALIAS msk_geometry)
target_include_directories(msk_geometry PUBLIC include PRIVATE src)
target_link_libraries(msk_geometry PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL msk_warnings)
