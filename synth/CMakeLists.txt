# tausynth::synth: matrix-variable modelling, NLP over Cholesky factors, Ipopt, NLopt searches.
# Private dependencies: roads for the one enum-name helper (tausynth/roads/enum_string.h, header
# only); sim for two purposes: the bessel_legendre design, which searches its gain on sim's exact
# delayed-loop H-infinity norm (true_norm_design.h), and sim's spectra.h, Eigen's eigenvalue and SVD
# solvers compiled in one place. No certificate uses sim's analyses (only those solvers), and sim
# never depends on synth.
tausynth_add_library(synth DEPS Eigen3::Eigen PRIVATE_DEPS PkgConfig::IPOPT NLopt::nlopt tausynth::roads tausynth::sim)

# The optional SDP libraries (top-level CMakeLists.txt). CSDP's library must be the shared one:
# the backend replaces its initparams and user_exit by symbol interposition (csdp_backend.cc).
if(TAUSYNTH_HAVE_CSDP)
  target_include_directories(tausynth_synth PRIVATE ${CSDP_INCLUDE_DIR})
  target_link_libraries(tausynth_synth PRIVATE ${CSDP_LIBRARY})
  target_compile_definitions(tausynth_synth PRIVATE TAUSYNTH_HAVE_CSDP)
endif()
if(TAUSYNTH_HAVE_DSDP)
  target_include_directories(tausynth_synth PRIVATE ${DSDP_INCLUDE_DIR})
  target_link_libraries(tausynth_synth PRIVATE ${DSDP_LIBRARY} ${LAPACK_LIBRARIES})
  target_compile_definitions(tausynth_synth PRIVATE TAUSYNTH_HAVE_DSDP)
endif()
if(TAUSYNTH_HAVE_SDPA)
  target_include_directories(tausynth_synth PRIVATE ${SDPA_INCLUDE_DIR})
  target_link_libraries(tausynth_synth PRIVATE ${SDPA_LIBRARY} ${SDPA_MUMPS_LIBRARY} ${SDPA_MUMPS_COMMON_LIBRARY}
                        ${SDPA_MPISEQ_LIBRARY} ${LAPACK_LIBRARIES})
  target_compile_definitions(tausynth_synth PRIVATE TAUSYNTH_HAVE_SDPA)
endif()
