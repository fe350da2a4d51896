/* Zeroed allocations that start on a page boundary, for data a hot loop reads together: a
 * block of at most one page then costs a single TLB entry. Freed with free(). */
#ifndef JAW_CORE_PAGE_ALLOC_H
#define JAW_CORE_PAGE_ALLOC_H

#include <stdlib.h>
#include <string.h>

#define JAW_PAGE_BYTES 4096u

/* `bytes` zeroed bytes at a page boundary (the size rounded up to whole pages, as
 * aligned_alloc requires); NULL when out of memory. */
static inline void *jaw_page_calloc(size_t bytes) {
  size_t n = (bytes + JAW_PAGE_BYTES - 1) / JAW_PAGE_BYTES * JAW_PAGE_BYTES;
  if (n < bytes) return NULL; /* overflow */
  void *p = aligned_alloc(JAW_PAGE_BYTES, n > 0 ? n : JAW_PAGE_BYTES);
  if (p) memset(p, 0, n > 0 ? n : JAW_PAGE_BYTES);
  return p;
}

#endif
