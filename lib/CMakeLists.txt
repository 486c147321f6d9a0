sailtraj_add_layer(sailtraj_lib DEPS Eigen3::Eigen)
