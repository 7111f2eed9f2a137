# host/mpi: extraction across the ranks of an MPI job (isohull::mpi; `mpirun -n P isohull
# extract`). Optional: built where MPI is (Debian: libopenmpi-dev); the library builds without.
# Installed where it is built: the package's config finds MPI for it (find_package(isohull
# COMPONENTS mpi)).
isohull_library(mpi extract_mpi.cpp interval_mpi.cpp write_mpi.cpp)
# MPI's C interface from C++, without the deprecated C++ bindings.
target_link_libraries(isohull_mpi PUBLIC isohull_cpu isohull_interval isohull_io MPI::MPI_CXX)
target_compile_definitions(isohull_mpi PUBLIC ISOHULL_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
set(ISOHULL_EXPORTED_TARGETS ${ISOHULL_EXPORTED_TARGETS} PARENT_SCOPE)
