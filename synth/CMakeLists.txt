# tausynth::synth: matrix-variable modelling, NLP over Cholesky factors, Ipopt, NLopt searches.
tausynth_add_library(synth DEPS Eigen3::Eigen PRIVATE_DEPS PkgConfig::IPOPT NLopt::nlopt tausynth::roads)
# roads privately: the one enum-name helper (tausynth/roads/enum_string.h), header only.
