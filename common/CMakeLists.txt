turnlab_module(common PUBLIC_DEPS Eigen3::Eigen)
