# tausynth::roads: road profiles (Eqs. 30-32), ISO 8608, PSD estimation, Ceres PSD fit.
tausynth_add_library(roads DEPS Eigen3::Eigen Ceres::ceres PkgConfig::FFTW3)
