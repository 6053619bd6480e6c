# The test wraps the public residual functor in Ceres itself (AutoDiffCostFunction, GradientChecker),
# so it links Ceres directly; imported targets are directory-scoped, hence the find_package here.
find_package(Ceres CONFIG REQUIRED)
snell_add_test(index_fit_test SOURCES index_fit_test.cpp LIBS snell::design Ceres::ceres)
snell_add_test(lens_design_test SOURCES lens_design_test.cpp LIBS snell::design Ceres::ceres)
snell_add_test(design_runs_test SOURCES design_runs_test.cpp LIBS snell::design)
snell_add_test(wavefront_residual_test SOURCES wavefront_residual_test.cpp LIBS snell::design Ceres::ceres)
