// Which instruction sets the DEM's Highway kernels (pair_kernel.cpp, grain_records.cpp) are
// compiled for: included by each before <hwy/foreach_target.h>. No include guard: the defines
// are guarded themselves.
//
// Highway 1.0.3 (Debian 12) leaves AVX3_DL out of the dispatch list even when the build's own
// baseline has it (-march=native on a Zen 4 or Ice Lake), and then refuses to compile; opting
// in is its documented way round that.
#ifndef HWY_WANT_AVX3_DL
#define HWY_WANT_AVX3_DL
#endif
// Every attainable target, the portable emulation included: the fallback on any x86-64 in a
// portable build, and the reference that tests compare the vector targets with.
#ifndef HWY_COMPILE_ALL_ATTAINABLE
#define HWY_COMPILE_ALL_ATTAINABLE
#endif
