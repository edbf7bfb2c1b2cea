// cuda_check.h — FPLAY_CUDA_CHECK wraps every CUDA runtime call; failures throw fplay::FileError-free
// std::runtime_error with file:line and the CUDA error string (STYLE.md §5, after llm.c's cudaCheck).
#pragma once
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace fplay::gpu {
[[noreturn]] inline void cudaFail(cudaError_t e, const char* call, const char* file, int line) {
  throw std::runtime_error(std::string(file) + ":" + std::to_string(line) + ": CUDA error in " + call + ": " +
                           cudaGetErrorName(e) + ": " + cudaGetErrorString(e));
}
}  // namespace fplay::gpu

#define FPLAY_CUDA_CHECK(call)                                                  \
  do {                                                                          \
    cudaError_t fplay_err_ = (call);                                            \
    if (fplay_err_ != cudaSuccess) ::fplay::gpu::cudaFail(fplay_err_, #call, __FILE__, __LINE__); \
  } while (0)

/// After a kernel launch: checks the launch itself (not completion).
#define FPLAY_CUDA_CHECK_LAUNCH() FPLAY_CUDA_CHECK(cudaGetLastError())
