# snell::core — the exact-predicate kernel. Public headers depend on nothing but the standard
# library; GMP and MPFR (the exact fallbacks) are private.
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)   # parallel BVH build

snell_add_library(core
  SOURCES
    src/refraction.cpp
    src/exact_refraction.cpp
    src/medium.cpp
    src/mesh.cpp
    src/intersect.cpp
    src/bvh.cpp
    src/sequential.cpp
    src/beam.cpp                 # how a field's rays enter a lens; ray aiming
    src/lens_analysis.cpp        # spot, through focus, fans, chromatic shift, OPD
    src/solid.cpp                # analytic solids in closed form
    src/scene.cpp                # sources
    src/trace.cpp                # the non-sequential tracer
  PUBLIC_DEPS Threads::Threads
  PRIVATE_DEPS gmpxx gmp mpfr TBB::tbb)

# Every certified filter's error bound (edge functions, slab tests, orientations) is derived for
# operations rounded as written: no contraction into FMAs anywhere in core, also where a source
# is compiled for an instruction set that has them (the BVH's x86-64-v3 traversal, a user's
# -march=native), which GCC would otherwise do by default in gnu++ modes.
target_compile_options(snell_core PRIVATE -ffp-contract=off)

# The refraction kernel (src/refraction_kernel.hpp) is pair (double + correction) arithmetic: its error-free
# transformations need every operation rounded as written, so no contraction into FMAs (also
# what makes its target clones bit-identical); its square roots take non-negative arguments
# only, so errno handling would only stop them from vectorising (-fopenmp-simd honours the batch
# loop's `omp simd`; no OpenMP runtime is involved). -fno-trapping-math lets GCC if-convert the
# kernel's selects without AVX-512 masks: with the default -ftrapping-math it keeps a few of
# them as branches (a floating-point operation on the untaken side "could trap"), and the
# AVX2 (x86-64-v3) clone of the batch loop then did not vectorise at all. Nothing reads the
# floating-point exception flags. None of this changes a result. -fschedule-insns
# -fsched-pressure (instruction scheduling before register allocation, which GCC leaves off on
# x86; GCC's flags, Clang has neither) made the batch 3 % faster in alternating runs on an Ice
# Lake Xeon, the scalar path no slower; without them the batch is 12 % slower on a Zen 3 EPYC
# (85.5 against 76.0 us per 4,096 random rays, 2026-12-23).
set_source_files_properties(src/refraction.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math;-ffp-contract=off;-fopenmp-simd;$<$<CXX_COMPILER_ID:GNU>:-fschedule-insns;-fsched-pressure>")
