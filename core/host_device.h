// host_device.h — FPLAY_HOST_DEVICE marks small inline functions that core/ defines once and gpu/ also compiles for
// the device (nvcc defines __CUDACC__), so the CPU and the GPU run the same operations. core/ includes no CUDA
// header: outside nvcc the macro is empty.
#pragma once
#if defined(__CUDACC__)
#define FPLAY_HOST_DEVICE __host__ __device__
#else
#define FPLAY_HOST_DEVICE
#endif
