adaptsph_builtin_family(adaptsph_kernels SOURCES gaussian.cpp cubic_spline.cpp wendland.cpp register.cpp)
