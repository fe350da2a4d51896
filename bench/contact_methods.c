/* Bench helper: summaries and table rows of the compared contact methods. */
#include "contact_methods.h"

#include <stdlib.h>
#include <string.h>

const char *bench_method_name(int m) {
  static const char *names[BENCH_METHODS] = {"shipped_phase", "shipped_detect",  "shipped_solve",
                                             "gimpact_bvh",   "gimpact_gimpact", "fcl"};
  return m >= 0 && m < BENCH_METHODS ? names[m] : "?";
}

/* Ratio a / b, 0 when b is not positive. */
static double ratio(double a, double b) { return b > 0 ? a / b : 0; }

bench_summary bench_summarise(const bench_sample *samples, int n, int m) {
  bench_summary s;
  memset(&s, 0, sizeof(s));
  double *x = malloc(sizeof(double) * (size_t)(n ? n : 1));
  double *det = malloc(sizeof(double) * (size_t)(n ? n : 1));
  double *ph = malloc(sizeof(double) * (size_t)(n ? n : 1));
  if (!x || !det || !ph) goto done;
  /* the poses this method was timed on, and the shipped times there */
  int k = 0, with = 0;
  for (int i = 0; i < n; ++i) {
    const bench_sample *row = &samples[(size_t)i * BENCH_METHODS];
    if (row[m].us < 0) continue;
    x[k] = row[m].us;
    det[k] = row[BENCH_SHIPPED_DETECT].us;
    ph[k] = row[BENCH_SHIPPED_PHASE].us;
    s.contacts_mean += row[m].contacts;
    s.kept_mean += row[m].kept;
    with += row[m].contacts > 0;
    k++;
  }
  s.t = bench_stats_of(x, k);
  if (k > 0) {
    s.contacts_mean /= k;
    s.kept_mean /= k;
    s.contacts_poses_frac = (double)with / k;
    bench_stats d = bench_stats_of(det, k), p = bench_stats_of(ph, k);
    s.ratio_detect[0] = ratio(s.t.mean, d.mean);
    s.ratio_detect[1] = ratio(s.t.p50, d.p50);
    s.ratio_detect[2] = ratio(s.t.p95, d.p95);
    s.ratio_phase[0] = ratio(s.t.mean, p.mean);
    s.ratio_phase[1] = ratio(s.t.p50, p.p50);
    s.ratio_phase[2] = ratio(s.t.p95, p.p95);
  }
done:
  free(x);
  free(det);
  free(ph);
  return s;
}

void bench_print_header(FILE *f) {
  fprintf(f, "  %-16s %9s %10s %10s %10s %24s %24s %10s %8s\n", "method", "poses", "mean_us",
          "p50_us", "p95_us", "x_detect mean/p50/p95", "x_phase mean/p50/p95", "contacts", "kept");
}

void bench_print_row(FILE *f, int m, int poses_total, const bench_summary *s, const char *note) {
  char poses[32], rd[48], rp[48];
  snprintf(poses, sizeof(poses), "%d/%d", s->t.n, poses_total);
  if (m == BENCH_SHIPPED_DETECT || s->t.n == 0)
    snprintf(rd, sizeof(rd), "-");
  else
    snprintf(rd, sizeof(rd), "%.1f / %.1f / %.1f", s->ratio_detect[0], s->ratio_detect[1],
             s->ratio_detect[2]);
  if (m == BENCH_SHIPPED_PHASE || s->t.n == 0)
    snprintf(rp, sizeof(rp), "-");
  else
    snprintf(rp, sizeof(rp), "%.2f / %.2f / %.2f", s->ratio_phase[0], s->ratio_phase[1],
             s->ratio_phase[2]);
  if (s->t.n == 0) {
    fprintf(f, "  %-16s %9s %s\n", bench_method_name(m), poses, note && note[0] ? note : "skipped");
    return;
  }
  fprintf(f, "  %-16s %9s %10.1f %10.1f %10.1f %24s %24s %10.1f %8.1f %s\n", bench_method_name(m),
          poses, s->t.mean, s->t.p50, s->t.p95, rd, rp, s->contacts_mean, s->kept_mean,
          note ? note : "");
}
