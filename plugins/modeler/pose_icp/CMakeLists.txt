# PCL stays in this one translation unit: its headers cost 5-20 s each.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree search filters registration)
find_package(Ceres 2.0 REQUIRED)  # registration: joint
vantage_add_plugin(modeler pose_icp SOURCES pose_icp.cpp
  LIBRARIES pcl_common pcl_kdtree pcl_search pcl_filters pcl_registration nanoflann::nanoflann Ceres::ceres)
target_include_directories(vantage_modeler_pose_icp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# GCC 12 raises false -Warray-bounds from Eigen inside PCL's ICP.
target_compile_options(vantage_modeler_pose_icp PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
