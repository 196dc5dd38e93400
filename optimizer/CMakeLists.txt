# Gain tuning and worst-case search over Monte-Carlo objectives (NLopt; pagmo2 for
# several objectives, private: no header of optimizer/ names a pagmo type).
add_library(ftclab_optimizer STATIC
  aggregate.cpp
  compare.cpp
  compare_pareto.cpp
  compare_spec.cpp
  falsify.cpp
  falsify_spec.cpp
  gains.cpp
  nlopt_names.cpp
  objective.cpp
  pareto.cpp
  pareto_tune.cpp
  search.cpp
  search_spec.cpp
  spec_fields.cpp
  spec_schemas.cpp
  tune.cpp
  tune_spec.cpp
)
add_library(ftclab::optimizer ALIAS ftclab_optimizer)
ftclab_use_pch(ftclab_optimizer)
target_link_libraries(ftclab_optimizer PUBLIC ftclab::core ftclab::montecarlo ${NLOPT_LIBRARIES})
target_link_libraries(ftclab_optimizer PRIVATE Pagmo::pagmo)
