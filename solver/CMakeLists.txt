sailtraj_add_layer(sailtraj_solver DEPS Eigen3::Eigen sailtraj_suitesparse)
