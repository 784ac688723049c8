#include "small_gemm.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>

#if defined(BELAY_HAVE_LIBXSMM) && defined(__x86_64__)
#include <libxsmm_cpuid.h>
#include <libxsmm_generator.h>
#include <sys/mman.h>
#define BELAY_SMALL_GEMM_JIT 1
#endif

namespace belay::stageqp::detail {

namespace {

void eigen_gemm(int m, int n, int k, const double* a, int lda, const double* b, int ldb, double* c,
                int ldc, bool accumulate) {
  using Stride = Eigen::OuterStride<>;
  const Eigen::Map<const Eigen::MatrixXd, 0, Stride> A(a, m, k, Stride(lda));
  const Eigen::Map<const Eigen::MatrixXd, 0, Stride> B(b, k, n, Stride(ldb));
  Eigen::Map<Eigen::MatrixXd, 0, Stride> C(c, m, n, Stride(ldc));
  if (accumulate)
    C.noalias() += A * B;
  else
    C.noalias() = A * B;
}

#ifdef BELAY_SMALL_GEMM_JIT
// Only libxsmm's code generator (libxsmmgen) is used, not the library around it: that one sets
// itself up from a constructor which, among other things, putenv()s OMP_PROC_BIND into the
// process's environment from its own static storage (a dangling entry once a plugin that
// loaded it is unloaded). The kernels are generated here, once per shape, into pages of their
// own, and kept for the life of the process.
using Kernel = void (*)(const double*, const double*, double*);

// The CPU's instruction set as libxsmm's generator names it; 0: no kernels (Eigen's products).
// BELAY_SMALL_GEMM=eigen in the environment turns them off (for measuring both in one build).
int target_arch() {
  if (const char* e = std::getenv("BELAY_SMALL_GEMM"); e && std::strcmp(e, "eigen") == 0) return 0;
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512vl"))
    return LIBXSMM_X86_AVX512_CORE;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return LIBXSMM_X86_AVX2;
  return 0;
}

// Shapes -> kernels: a fixed open-addressing table (no allocation after the first use of a
// shape), read without a lock, written under one. A slot's key is written before its state is
// published; a shape without a kernel is kept too (fn null), so that it is not tried again.
struct Slot {
  std::atomic<int> state{0};  // 0 empty, 1 ready
  int m = 0, n = 0, k = 0, lda = 0, ldb = 0, ldc = 0, beta = 0;
  Kernel fn = nullptr;
};
constexpr int kSlots = 4096;
Slot table[kSlots];
std::mutex table_mutex;
int table_used = 0;
unsigned char code_buffer[1 << 18];  // the generator's output, under table_mutex

unsigned slot_of(int m, int n, int k, int lda, int ldb, int ldc, int beta) {
  unsigned h = 2166136261u;
  for (int v : {m, n, k, lda, ldb, ldc, beta}) h = (h ^ static_cast<unsigned>(v)) * 16777619u;
  return h % kSlots;
}

bool same(const Slot& s, int m, int n, int k, int lda, int ldb, int ldc, int beta) {
  return s.m == m && s.n == n && s.k == k && s.lda == lda && s.ldb == ldb && s.ldc == ldc &&
         s.beta == beta;
}

Kernel generate(int arch, int m, int n, int k, int lda, int ldb, int ldc, int beta) {
  libxsmm_descriptor_blob blob;
  const libxsmm_gemm_descriptor* d = libxsmm_dgemm_descriptor_init(
      &blob, m, n, k, lda, ldb, ldc, 1.0, beta, LIBXSMM_GEMM_FLAG_NONE, LIBXSMM_GEMM_PREFETCH_NONE);
  if (!d) return nullptr;
  libxsmm_generated_code gc;
  std::memset(&gc, 0, sizeof gc);
  gc.generated_code = code_buffer;
  gc.buffer_size = sizeof code_buffer;
  gc.code_type = 2;  // machine code
  gc.arch = static_cast<unsigned>(arch);
  libxsmm_generator_gemm_kernel(&gc, d);
  if (gc.last_error != 0 || gc.code_size == 0) return nullptr;
  void* p = mmap(nullptr, gc.code_size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return nullptr;
  std::memcpy(p, code_buffer, gc.code_size);
  if (mprotect(p, gc.code_size, PROT_READ | PROT_EXEC) != 0) {
    munmap(p, gc.code_size);
    return nullptr;
  }
  return reinterpret_cast<Kernel>(p);
}

Kernel kernel(int m, int n, int k, int lda, int ldb, int ldc, int beta) {
  static const int arch = target_arch();
  if (arch == 0) return nullptr;
  const unsigned start = slot_of(m, n, k, lda, ldb, ldc, beta);
  for (unsigned i = start, probes = 0; probes < kSlots; i = (i + 1) % kSlots, ++probes) {
    const Slot& s = table[i];
    if (s.state.load(std::memory_order_acquire) == 0) break;
    if (same(s, m, n, k, lda, ldb, ldc, beta)) return s.fn;
  }
  const std::lock_guard<std::mutex> lock(table_mutex);
  if (table_used >= kSlots / 2) return nullptr;  // full enough: Eigen from here on
  unsigned i = start;
  for (;; i = (i + 1) % kSlots) {
    Slot& s = table[i];
    if (s.state.load(std::memory_order_relaxed) == 0) break;
    if (same(s, m, n, k, lda, ldb, ldc, beta)) return s.fn;  // another thread made it
  }
  Slot& s = table[i];
  s.m = m, s.n = n, s.k = k, s.lda = lda, s.ldb = ldb, s.ldc = ldc, s.beta = beta;
  s.fn = generate(arch, m, n, k, lda, ldb, ldc, beta);
  ++table_used;
  s.state.store(1, std::memory_order_release);
  return s.fn;
}
#endif

}  // namespace

bool gemm_uses_libxsmm() {
#ifdef BELAY_SMALL_GEMM_JIT
  return kernel(8, 8, 8, 8, 8, 8, 0) != nullptr;
#else
  return false;
#endif
}

void gemm(int m, int n, int k, const double* a, int lda, const double* b, int ldb, double* c,
          int ldc, bool accumulate) {
  if (m == 0 || n == 0) return;
  if (k == 0) {
    if (!accumulate)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < m; ++i) c[static_cast<std::ptrdiff_t>(j) * ldc + i] = 0;
    return;
  }
#ifdef BELAY_SMALL_GEMM_JIT
  if (m <= kMaxDim && n <= kMaxDim && k <= kMaxDim)
    if (const Kernel f = kernel(m, n, k, lda, ldb, ldc, accumulate ? 1 : 0)) {
      f(a, b, c);
      // The kernels leave the vector registers' upper halves dirty; code compiled for SSE (the
      // portable build) then pays for every instruction (the jump's solve() took 2.3x as long).
      // Nothing is live in vector registers across the call, and the kernels ran, so the CPU
      // has AVX.
      asm volatile("vzeroupper" ::: "memory");
      return;
    }
#endif
  eigen_gemm(m, n, k, a, lda, b, ldb, c, ldc, accumulate);
}

}  // namespace belay::stageqp::detail
