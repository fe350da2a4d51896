/* Minimal streaming JSON writer (objects, arrays, strings, numbers). */
#ifndef JAW_OUTPUT_JSON_H
#define JAW_OUTPUT_JSON_H

#include <stdio.h>

typedef struct jaw_json {
  FILE *f;
  int depth;
  int first[32]; /* 1 until the first member at each depth */
} jaw_json;

void jaw_json_begin(jaw_json *j, FILE *f);
void jaw_json_end(jaw_json *j);
void jaw_json_object_open(jaw_json *j, const char *key);
void jaw_json_object_close(jaw_json *j);
void jaw_json_array_open(jaw_json *j, const char *key);
void jaw_json_array_close(jaw_json *j);
void jaw_json_string(jaw_json *j, const char *key, const char *value);
/* Non-finite numbers are written as null. */
void jaw_json_number(jaw_json *j, const char *key, double value);
void jaw_json_int(jaw_json *j, const char *key, long value);

#endif
