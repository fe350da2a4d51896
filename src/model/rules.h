/* Private: the value rules of model fields, written once. The YAML loader
 * checks a rule where its key is given (reporting line and column);
 * jaw_model_def_validate checks it on a def built in code (reporting the
 * key, e.g. "muscles.max_force_N", and the element index).
 *
 * A rule set belongs to one struct of the def (one mapping of the model
 * file); a rule names a field by its file key, gives its range, and may
 * apply only to some models of the element (bit 1 << kind), may let a def
 * hold 0 meaning "unset" for some models, and may bound the value by another
 * field of the same struct. Rules of several fields together (counts,
 * names, kinds, the Hill tendon conditions, slack kinds) stay code. */
#ifndef JAW_MODEL_RULES_H
#define JAW_MODEL_RULES_H

#include <stddef.h>

#include "jawsim/model.h"

typedef enum jaw_rule_type {
  JAW_RULE_NUMBER, /* a double field */
  JAW_RULE_INT,    /* an int field; the range's lo is its minimum */
  JAW_RULE_KEY     /* a key that is not a number: only which models take it */
} jaw_rule_type;

/* How a value relates to the field named by a rule's `bound`. */
typedef enum jaw_rule_bound {
  JAW_BOUND_NONE,
  JAW_BOUND_GT,
  JAW_BOUND_LE,
  JAW_BOUND_LT
} jaw_rule_bound;

typedef struct jaw_rule {
  const char *key; /* key in the model file, and the field's name */
  jaw_rule_type type;
  size_t offset;                  /* of the field in its struct */
  double lo, hi;                  /* the range; -INFINITY / INFINITY: open-ended */
  unsigned char lo_open, hi_open; /* 1: lo < v (v < hi), 0: lo <= v (v <= hi) */
  unsigned kinds;                 /* models (bit 1 << kind) that take the key; 0: all */
  unsigned required_kinds;        /* models whose files must give the key (jaw_yload_rules) */
  unsigned zero_kinds; /* models whose defs may hold 0 here, meaning `zero` (files omit the key) */
  const char *zero;
  jaw_rule_bound bound_rel; /* the value against the field named `bound` */
  const char *bound;
  /* 1: hi is a cap of what the engine represents rather than a range of the quantity; the
   * requirement names it only for a value beyond it */
  unsigned char cap;
} jaw_rule;

typedef struct jaw_rule_set {
  const char *section;           /* key prefix of validation errors, e.g. "muscles" */
  const char *what;              /* element noun of validation messages, e.g. "muscle" */
  const char *kind_noun;         /* "model", "bolus model", "law"; NULL: no kinds */
  const char *const *kind_names; /* NULL-terminated, in kind order */
  const jaw_rule *rules;
  int count;
} jaw_rule_set;

extern const jaw_rule_set jaw_rules_body_mass;    /* jaw_body_def, key `mass:` */
extern const jaw_rule_set jaw_rules_body_damping; /* jaw_body_def, key `damping:` */
extern const jaw_rule_set jaw_rules_muscle;       /* jaw_hill_params of a muscle */
extern const jaw_rule_set jaw_rules_muscle_def;   /* jaw_muscle_def */
extern const jaw_rule_set jaw_rules_contact;      /* jaw_contact_settings */
extern const jaw_rule_set jaw_rules_contact_def;  /* jaw_model_def (contact keys kept there) */
extern const jaw_rule_set jaw_rules_pair;         /* jaw_contact_def (kinds: its law) */
extern const jaw_rule_set jaw_rules_pair_region;  /* jaw_contact_def, key `region:` */
extern const jaw_rule_set jaw_rules_probe;        /* jaw_force_probe_def */
extern const jaw_rule_set jaw_rules_simulation;   /* jaw_sim_settings */
extern const jaw_rule_set jaw_rules_channel;      /* jaw_channel_def */
extern const jaw_rule_set jaw_rules_bspline;      /* jaw_bspline_segment_def */
extern const jaw_rule_set jaw_rules_mvc;          /* jaw_emg_mvc_def */
extern const jaw_rule_set jaw_rules_bolus;        /* jaw_bolus_def (kinds: its model) */
extern const jaw_rule_set jaw_rules_ligament;     /* jaw_ligament_def */

/* The rule of `key`, or NULL. */
const jaw_rule *jaw_rule_find(const jaw_rule_set *rs, const char *key);

/* Does the rule apply to an element of model `kind` (-1: any)? */
int jaw_rule_applies(const jaw_rule *r, int kind);

/* Is v inside the rule's range? (Not the bound.) */
int jaw_rule_range_ok(const jaw_rule *r, double v);

/* The range as a requirement: "> 0", "in [0, 1)", "an integer >= 1", ... (a cap left out) */
void jaw_rule_range_text(const jaw_rule *r, char *buf, size_t size);

/* The requirement that v fails: the range text, or for a value beyond a cap "at most 100
 * (the largest the engine takes)". */
void jaw_rule_requirement(const jaw_rule *r, double v, char *buf, size_t size);

/* Is v right against the rule's bound in struct `base`? 1 when there is no
 * bound; else *req (size bytes) is the requirement, e.g. "> opt_length_mm (120)". */
int jaw_rule_bound_ok(const jaw_rule_set *rs, const jaw_rule *r, const void *base, double v,
                      char *req, size_t size);

/* The value of the rule's field in `base` (ints as doubles). */
double jaw_rule_get(const jaw_rule *r, const void *base);

/* Store v in the rule's field in `base`. */
void jaw_rule_set_value(const jaw_rule *r, void *base, double v);

/* "peck, zajac and three_element": the names of the models of `kinds`. */
void jaw_rule_models_text(const jaw_rule_set *rs, unsigned kinds, char *buf, size_t size);

/* Check rule `key` (NULL: every rule) of rs on struct `base`, an element of
 * model `kind` (-1: none) named `name`, index `index`; the first violation
 * goes to err via jaw_model_def_fail. */
jaw_status jaw_rules_validate(const jaw_model_def *def, const jaw_rule_set *rs, const char *key,
                              const void *base, int kind, long index, const char *name,
                              jaw_error *err);

#endif
