# fictitious: state layout, strata, constant vector fields, Lie brackets, controllability.
strata_add_module(fictitious PUBLIC_DEPS strata::geometry Eigen3::Eigen)
