/* DIR/report.html: a run's summary, warnings, model facts and plots on one page. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/atomic_file.h"
#include "jawsim/output.h"
#include "output/fs.h"
#include "output/svg.h"

/* What each summary.json entry means, in the order shown; entries not listed follow. */
static const struct {
  const char *key, *label, *unit;
} k_rows[] = {
    {"max_opening_mm", "largest inter-incisal opening", "mm"},
    {"max_incisal_displacement_mm", "largest incisal point displacement", "mm"},
    {"max_lateral_mm", "largest lateral excursion", "mm"},
    {"max_condyle_translation_mm", "largest condyle translation", "mm"},
    {"max_condyle_forward_mm", "largest forward condyle translation", "mm"},
    {"peak_tmj_force_left_N", "peak TMJ force, left", "N"},
    {"peak_tmj_force_right_N", "peak TMJ force, right", "N"},
    {"peak_occlusal_force_N", "peak occlusal force", "N"},
    {"peak_other_force_N", "peak force of other pairs", "N"},
    {"max_penetration_mm", "deepest penetration", "mm"},
    {"final_incisal_offset_mm", "incisal point at the end, from its start", "mm"},
    {"final_occlusal_force_N", "occlusal force at the end", "N"},
    {"final_occlusal_contacts", "occlusal contact points at the end", ""},
    {"peak_region_force_N", "peak force per tooth (contact region)", "N"},
    {"final_region_force_N", "force per tooth at the end", "N"},
    {"peak_probe_force_N", "peak force per probe", "N"},
    {"peak_bolus_force_N", "peak force per food bolus", "N"},
    {"max_bolus_compression_mm", "largest compression per food bolus", "mm"},
    {"bolus_hits", "bolus hits", ""},
    {"bolus_collapses", "bolus collapses", ""},
    {"peak_ligament_tension_N", "peak tension per ligament", "N"},
    {"other_bodies", "other dynamic bodies", ""},
    {"loads", "external loads", ""},
    {"force_balance", "force balance at the end", ""},
    {"sim_time_s", "simulated time", "s"},
    {"wall_time_s", "wall time", "s"},
    {"real_time_factor", "real-time factor", "x"},
    {"substeps", "physics substeps", ""},
};

/* A JSON value as text: numbers with 4 significant digits (integers whole), objects as
 * "key value" lists, null as n/a. */
static void put_value(FILE *f, const cJSON *v, const char *unit) {
  if (cJSON_IsNumber(v)) {
    double x = v->valuedouble;
    if (x == floor(x) && fabs(x) < 1e9)
      fprintf(f, "%.0f", x);
    else
      fprintf(f, "%.4g", x);
    if (unit && unit[0]) fprintf(f, " %s", unit);
  } else if (cJSON_IsString(v)) {
    jaw_svg_put_text(f, v->valuestring);
  } else if (cJSON_IsObject(v) || cJSON_IsArray(v)) {
    int n = 0, shown = 0, numbers = 1;
    for (const cJSON *c = v->child; c; c = c->next)
      numbers &= cJSON_IsNumber(c);
    /* a list of numbers (per tooth, per ligament) runs on as text; anything else a line each */
    const char *sep = numbers ? " &middot; " : "<br>";
    for (const cJSON *c = v->child; c; c = c->next, ++n)
      if (!cJSON_IsNumber(c) || c->valuedouble != 0) {
        fputs(shown++ ? sep : "", f);
        if (c->string) {
          jaw_svg_put_text(f, c->string);
          fputs(": ", f);
        }
        put_value(f, c, unit);
      }
    if (n == 0)
      fputs("none", f);
    else if (shown == 0)
      fprintf(f, "<span class=\"dim\">all %d at 0</span>", n);
    else if (shown < n)
      fprintf(f, "%s<span class=\"dim\">%d more at 0</span>", sep, n - shown);
  } else {
    fputs("n/a", f);
  }
}

/* DIR/<name> copied into the page (an inline SVG plot); a note where it is missing. */
static void put_file(FILE *f, const char *dir, const char *name) {
  char path[JAW_ATOMIC_PATH_LEN];
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  FILE *in = fopen(path, "rb");
  if (!in) {
    fprintf(f, "<p class=\"dim\">%s was not written (jawsim plot DIR writes it).</p>\n", name);
    return;
  }
  char buf[65536];
  size_t n;
  fprintf(f, "<figure>");
  while ((n = fread(buf, 1, sizeof(buf), in)) > 0)
    fwrite(buf, 1, n, f);
  fprintf(f, "<figcaption>%s</figcaption></figure>\n", name);
  fclose(in);
}

static void model_facts(FILE *f, const jaw_model *m) {
  const jaw_model_def *d = &m->def;
  fputs("<h2>Model</h2>\n<table>\n", f);
  fputs("<tr><th>name</th><td>", f);
  jaw_svg_put_text(f, d->name);
  fputs("</td></tr>\n<tr><th>file</th><td>", f);
  jaw_svg_put_text(f, d->source_file[0] ? d->source_file : "(built in code)");
  fprintf(f,
          "</td></tr>\n<tr><th>simulation</th><td>%.4g s, output every %.4g s, %d physics "
          "substeps per output step</td></tr>\n",
          d->sim.duration_s, d->sim.step_s, d->sim.substeps);
  long tri = 0;
  for (int i = 0; i < m->num_meshes; ++i)
    tri += m->meshes[i].mesh ? m->meshes[i].mesh->num_triangles : 0;
  fprintf(f,
          "<tr><th>counts</th><td>%d bodies (%d dynamic), %d meshes, %ld triangles, %d muscles "
          "(%d fibres), %d ligaments, %d contact pairs, %d contact regions, %d probes, %d food "
          "boluses</td></tr>\n</table>\n",
          m->num_bodies, m->num_dynamic, m->num_meshes, tri, d->num_muscles, m->num_fibres,
          d->num_ligaments, d->num_contacts, d->num_regions, d->num_probes, d->num_boluses);
  fputs("<table>\n<tr><th>body</th><th>type</th><th>mass</th><th>meshes (triangles)</th></tr>\n",
        f);
  for (int b = 0; b < m->num_bodies; ++b) {
    fputs("<tr><td>", f);
    jaw_svg_put_text(f, m->bodies[b].def.name);
    int slot = m->dynamic_slot[b];
    fprintf(f, "</td><td>%s</td><td>", slot >= 0 ? "dynamic" : "static");
    if (slot >= 0)
      fprintf(f, "%.4g kg", m->frames[slot].mass_kg);
    else
      fputs("&ndash;", f);
    fputs("</td><td>", f);
    int first = 1;
    for (int i = 0; i < m->num_meshes; ++i) {
      if (m->meshes[i].body != b) continue;
      fputs(first ? "" : ", ", f);
      first = 0;
      jaw_svg_put_text(f, m->meshes[i].name);
      fprintf(f, " (%d%s)", m->meshes[i].mesh ? m->meshes[i].mesh->num_triangles : 0,
              m->meshes[i].report.closed ? "" : ", open");
    }
    fputs(first ? "&ndash;</td></tr>\n" : "</td></tr>\n", f);
  }
  fputs("</table>\n<details><summary>Muscles</summary>\n<table>\n<tr><th>muscle</th><th>group"
        "</th><th>largest force</th><th>fibres</th></tr>\n",
        f);
  for (int k = 0; k < d->num_muscles; ++k) {
    const jaw_muscle_def *mu = &d->muscles[k];
    fputs("<tr><td>", f);
    jaw_svg_put_text(f, mu->name);
    fputs("</td><td>", f);
    jaw_svg_put_text(f, mu->group);
    fprintf(f, "</td><td>%.4g N</td><td>%d</td></tr>\n", mu->hill.max_force_N,
            m->fibre_start[k + 1] - m->fibre_start[k]);
  }
  fputs("</table>\n</details>\n", f);
}

static const char k_style[] =
    "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:24px auto;max-width:1240px;"
    "color:#222}h1{font-size:22px}h2{font-size:18px;margin-top:28px}"
    "table{border-collapse:collapse;margin:8px 0}th,td{border:1px solid #ccc;padding:4px 8px;"
    "text-align:left;vertical-align:top;font-size:14px}th{background:#f3f3f3}"
    ".dim{color:#888}.warn{color:#a40}figure{margin:12px 0}figcaption{color:#888;"
    "font-size:12px}svg{max-width:100%;height:auto}a{color:#0072B2}td{max-width:760px}";

jaw_status jaw_report_write(const jaw_model *model, const char *dir, jaw_error *err) {
  if (!model || !dir)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "report: no model or directory");
  char path[JAW_ATOMIC_PATH_LEN];
  if ((size_t)snprintf(path, sizeof(path), "%s/summary.json", dir) >= sizeof(path) - 16)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "report: directory path too long");
  char *text = jaw_read_text(path);
  cJSON *sum = text ? cJSON_Parse(text) : NULL;
  free(text);
  if (!sum)
    return jaw_error_set(err, JAW_STATUS_ERR_FORMAT, path, -1, -1, NULL, -1,
                         "report: cannot read the run's summary");
  snprintf(path, sizeof(path), "%s/report.html", dir);
  jaw_atomic_file af;
  jaw_status st = jaw_atomic_open(&af, path, err);
  if (st != JAW_STATUS_OK) {
    cJSON_Delete(sum);
    return st;
  }
  FILE *f = af.f;
  fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>jawsim run: ",
        f);
  jaw_svg_put_text(f, model->def.name);
  fprintf(f, "</title>\n<style>%s</style></head><body>\n<h1>jawsim run: ", k_style);
  jaw_svg_put_text(f, model->def.name);
  fputs("</h1>\n<p><a href=\"view.html\">3D viewer</a> (view.html; made by <code>jawsim view "
        "DIR</code>) &middot; the numbers: <a href=\"summary.json\">summary.json</a>, "
        "<a href=\"trace.csv\">trace.csv</a>, <a href=\"contacts.csv\">contacts.csv</a>, "
        "<a href=\"muscles.csv\">muscles.csv</a>, <a href=\"ligaments.csv\">ligaments.csv</a>"
        "</p>\n",
        f);
  const cJSON *warn = cJSON_GetObjectItemCaseSensitive(sum, "warnings");
  int nw = cJSON_GetArraySize(warn);
  fprintf(f, "<h2>Warnings (%d)</h2>\n", nw);
  if (nw > 0) {
    fputs("<ul class=\"warn\">\n", f);
    for (const cJSON *w = warn->child; w; w = w->next) {
      fputs("<li>", f);
      jaw_svg_put_text(f, cJSON_IsString(w) ? w->valuestring : "?");
      fputs("</li>\n", f);
    }
    fputs("</ul>\n", f);
  } else {
    fputs("<p>none</p>\n", f);
  }
  fputs("<h2>Summary</h2>\n<table>\n", f);
  size_t nr = sizeof(k_rows) / sizeof(k_rows[0]);
  for (size_t i = 0; i < nr; ++i) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(sum, k_rows[i].key);
    if (!v) continue;
    fputs("<tr><th>", f);
    jaw_svg_put_text(f, k_rows[i].label);
    fputs("</th><td>", f);
    put_value(f, v, k_rows[i].unit);
    fputs("</td></tr>\n", f);
  }
  for (const cJSON *v = sum->child; v; v = v->next) { /* the entries not listed above */
    int listed = !strcmp(v->string, "warnings") || !strcmp(v->string, "model");
    for (size_t i = 0; i < nr && !listed; ++i)
      listed = !strcmp(v->string, k_rows[i].key);
    if (listed) continue;
    fputs("<tr><th>", f);
    jaw_svg_put_text(f, v->string);
    fputs("</th><td>", f);
    put_value(f, v, "");
    fputs("</td></tr>\n", f);
  }
  fputs("</table>\n", f);
  model_facts(f, model);
  fputs("<h2>Paths</h2>\n", f);
  put_file(f, dir, "incisal_path.svg");
  fputs("<h2>Forces</h2>\n", f);
  put_file(f, dir, "forces.svg");
  fputs("</body></html>\n", f);
  cJSON_Delete(sum);
  st = jaw_atomic_close(&af, err);
  if (st == JAW_STATUS_OK) st = jaw_atomic_commit(&af, err);
  if (st != JAW_STATUS_OK) jaw_atomic_abort(&af);
  return st;
}
