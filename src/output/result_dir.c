/* A run's result set committed as a whole (see result_dir.h). */
#define _GNU_SOURCE /* renameat2 */
#include "output/result_dir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output/fs.h"

#ifndef RENAME_EXCHANGE
#define RENAME_EXCHANGE (1 << 1)
#endif

int (*jaw_result_dir_rename_fault)(const char *from, const char *to);

/* Name of the marker in an inner .old directory once every previous file is in it. */
#define OLD_COMPLETE ".complete"
#define PATH_CAP JAW_ATOMIC_PATH_LEN

int jaw_result_name_is(const char *name) {
  static const char *const fixed[] = {
      "trace.csv",          "muscles.csv",      "contacts.csv", "ligaments.csv", "summary.json",
      "contact_points.csv", "incisal_path.svg", "forces.svg",   "model.yaml",    "report.html"};
  for (size_t i = 0; i < sizeof(fixed) / sizeof(fixed[0]); ++i)
    if (strcmp(name, fixed[i]) == 0) return 1;
  size_t n = strlen(name);
  return strncmp(name, "pressure_", 9) == 0 && n > 13 && strcmp(name + n - 4, ".ply") == 0;
}

/* The fault hook's verdict on a rename (0: go ahead); sets errno. */
static int fault(const char *from, const char *to) {
  int e = jaw_result_dir_rename_fault ? jaw_result_dir_rename_fault(from, to) : 0;
  if (e) errno = e;
  return e;
}

/* rename(), and the atomic exchange of two directories, through the fault hook. */
static int do_rename(const char *from, const char *to) {
  return fault(from, to) ? -1 : rename(from, to);
}

static int do_exchange(const char *a, const char *b) {
  return fault(a, b) ? -1 : renameat2(AT_FDCWD, a, AT_FDCWD, b, RENAME_EXCHANGE);
}

static int join(char *out, const char *dir, const char *name) {
  return (size_t)snprintf(out, PATH_CAP, "%s/%s", dir, name) < PATH_CAP ? 0 : -1;
}

/* Does the process `pid` no longer exist? */
static int pid_dead(long pid) {
  if (pid <= 0 || pid == (long)getpid()) return 0;
  errno = 0;
  return kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

/* The pid of a name "<prefix><digits>", or 0. */
static long tagged_pid(const char *name, const char *prefix) {
  size_t n = strlen(prefix);
  if (strncmp(name, prefix, n) != 0) return 0;
  const char *p = name + n;
  if (!*p || strlen(p) > 9) return 0;
  for (const char *q = p; *q; ++q)
    if (*q < '0' || *q > '9') return 0;
  return strtol(p, NULL, 10);
}

/* Is `name` a temporary file of atomic_file.h (".<x>.tmp.<digits>")? */
static int atomic_tmp_name(const char *name) {
  const char *t = strstr(name, ".tmp.");
  if (name[0] != '.' || !t) return 0;
  return tagged_pid(t, ".tmp.") > 0;
}

/* Empty and remove a directory `old` that held (or was to become) a result of `dir`:
 * result files, temporary files and the marker are removed, and so is every name that is
 * the same file as that name in `dir` (a user's file hard-linked there). Anything else (a
 * user's file that appeared in `dir` during the commit) is moved into `dir` when the name is
 * free there, else left, and `old` kept. */
static void clean_old(const char *old, const char *dir) {
  DIR *d = opendir(old);
  if (!d) return;
  for (struct dirent *e; (e = readdir(d));) {
    const char *n = e->d_name;
    if (!strcmp(n, ".") || !strcmp(n, "..")) continue;
    char p[PATH_CAP], q[PATH_CAP];
    struct stat so, sd;
    if (join(p, old, n) != 0 || lstat(p, &so) != 0) continue;
    if (S_ISDIR(so.st_mode)) continue;
    if (jaw_result_name_is(n) || atomic_tmp_name(n) || !strcmp(n, OLD_COMPLETE)) {
      unlink(p);
      continue;
    }
    if (join(q, dir, n) != 0) continue;
    if (lstat(q, &sd) == 0) {
      if (sd.st_dev == so.st_dev && sd.st_ino == so.st_ino) unlink(p);
    } else if (errno == ENOENT) {
      rename(p, q);
    }
  }
  closedir(d);
  rmdir(old);
}

/* Move every result file of `from` into `to`, recording the names in `moved` (cap). On
 * failure the moved ones go back and -1 is returned with errno of the failed rename. */
static int move_results(const char *from, const char *to, char (*moved)[256], int cap,
                        int *num_moved, char *failed, size_t failed_cap) {
  *num_moved = 0;
  DIR *d = opendir(from);
  if (!d) return -1;
  int rc = 0, e = 0;
  for (struct dirent *de; (de = readdir(d));) {
    const char *n = de->d_name;
    if (!jaw_result_name_is(n) || strlen(n) >= 256) continue;
    char p[PATH_CAP], q[PATH_CAP];
    if (join(p, from, n) != 0 || join(q, to, n) != 0 || *num_moved == cap) {
      rc = -1, e = ENAMETOOLONG;
      snprintf(failed, failed_cap, "%s", n);
      break;
    }
    if (do_rename(p, q) != 0) {
      rc = -1, e = errno;
      snprintf(failed, failed_cap, "%s/%s", from, n);
      break;
    }
    snprintf(moved[(*num_moved)++], 256, "%s", n);
  }
  closedir(d);
  if (rc != 0) {
    for (int i = 0; i < *num_moved; ++i) {
      char p[PATH_CAP], q[PATH_CAP];
      if (join(p, from, moved[i]) == 0 && join(q, to, moved[i]) == 0) rename(q, p);
    }
    *num_moved = 0;
    errno = e;
  }
  return rc;
}

/* Most result files of one run (pressure maps included) the inner commit moves. */
#define MAX_RESULT_FILES 4096

/* Inner commit: D's previous result files into D/.jawsim.old.<pid> (then the marker), the
 * staged ones into D; a failure moves everything back. */
static jaw_status commit_inner(jaw_result_dir *rd, jaw_error *err) {
  char old[PATH_CAP], mark[PATH_CAP], failed[PATH_CAP] = "";
  if ((size_t)snprintf(old, sizeof old, "%s/.jawsim.old.%ld", rd->target, (long)getpid()) >=
          sizeof old ||
      join(mark, old, OLD_COMPLETE) != 0)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, rd->target, -1, -1, NULL, -1,
                         "results '%s': path too long", rd->target);
  char(*prev)[256] = malloc(sizeof(*prev) * MAX_RESULT_FILES);
  char(*next)[256] = malloc(sizeof(*next) * MAX_RESULT_FILES);
  jaw_status st = JAW_STATUS_OK;
  int np = 0, nn = 0, e = 0;
  if (!prev || !next) {
    st = jaw_error_set(err, JAW_STATUS_ERR_NOMEM, NULL, -1, -1, NULL, -1, "results: out of memory");
    goto out;
  }
  if (mkdir(old, 0700) != 0) {
    e = errno;
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                       "cannot commit the results to '%s': cannot make '%s': %s", rd->target, old,
                       strerror(e));
    goto out;
  }
  if (move_results(rd->target, old, prev, MAX_RESULT_FILES, &np, failed, sizeof failed) != 0) {
    e = errno;
    rmdir(old);
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                       "cannot commit the results to '%s': cannot move the previous '%s' aside: "
                       "%s; the previous results are unchanged",
                       rd->target, failed, strerror(e));
    goto out;
  }
  FILE *m = fopen(mark, "wb");
  if (!m || fclose(m) != 0 ||
      move_results(rd->stage, rd->target, next, MAX_RESULT_FILES, &nn, failed, sizeof failed) !=
          0) {
    e = errno ? errno : EIO;
    unlink(mark);
    for (int i = 0; i < np; ++i) {
      char p[PATH_CAP], q[PATH_CAP];
      if (join(p, rd->target, prev[i]) == 0 && join(q, old, prev[i]) == 0) rename(q, p);
    }
    rmdir(old);
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                       "cannot commit the results to '%s': cannot move '%s' into place: %s; the "
                       "previous results are unchanged",
                       rd->target, failed[0] ? failed : mark, strerror(e));
    goto out;
  }
  clean_old(old, rd->target);
out:
  free(prev);
  free(next);
  return st;
}

/* Clean up after dead runs: sibling staging and .old directories in `parent`, inner ones
 * in D. Returns how many were handled; *restored set when a previous result came back. */
static int cleanup_dead(jaw_result_dir *rd, const char *parent, const char *base, int *restored) {
  int handled = 0;
  char stage_pre[PATH_CAP], old_pre[PATH_CAP];
  snprintf(stage_pre, sizeof stage_pre, ".%s.stage.", base);
  snprintf(old_pre, sizeof old_pre, ".%s.old.", base);
  DIR *d = parent[0] && base[0] ? opendir(parent) : NULL;
  for (struct dirent *e; d && (e = readdir(d));) {
    long ps = tagged_pid(e->d_name, stage_pre), po = tagged_pid(e->d_name, old_pre);
    if (!pid_dead(ps ? ps : po)) continue;
    char p[PATH_CAP];
    if (join(p, parent, e->d_name) != 0) continue;
    struct stat sd;
    if (po && lstat(rd->target, &sd) != 0 && errno == ENOENT && rename(p, rd->target) == 0) {
      *restored = 1; /* killed between the two renames of a commit */
    } else {
      clean_old(p, rd->target);
    }
    ++handled;
  }
  if (d) closedir(d);
  d = opendir(rd->target);
  for (struct dirent *e; d && (e = readdir(d));) {
    long ps = tagged_pid(e->d_name, ".jawsim.stage."), po = tagged_pid(e->d_name, ".jawsim.old.");
    if (!pid_dead(ps ? ps : po)) continue;
    char p[PATH_CAP], mark[PATH_CAP];
    if (join(p, rd->target, e->d_name) != 0 || join(mark, p, OLD_COMPLETE) != 0) continue;
    if (po) {
      /* an interrupted inner commit: with the marker, D's result files are the new run's
       * (partial): they go; then every previous file comes back */
      struct stat sm;
      if (lstat(mark, &sm) == 0) {
        DIR *dd = opendir(rd->target);
        for (struct dirent *f; dd && (f = readdir(dd));) {
          char q[PATH_CAP];
          if (jaw_result_name_is(f->d_name) && join(q, rd->target, f->d_name) == 0) unlink(q);
        }
        if (dd) closedir(dd);
      }
      DIR *od = opendir(p);
      for (struct dirent *f; od && (f = readdir(od));) {
        char q[PATH_CAP], r[PATH_CAP];
        if (jaw_result_name_is(f->d_name) && join(q, p, f->d_name) == 0 &&
            join(r, rd->target, f->d_name) == 0 && access(r, F_OK) != 0)
          rename(q, r);
      }
      if (od) closedir(od);
      *restored = 1;
    }
    clean_old(p, rd->target);
    ++handled;
  }
  if (d) closedir(d);
  return handled;
}

jaw_status jaw_result_dir_begin(jaw_result_dir *rd, const char *dir, jaw_error *err) {
  memset(rd, 0, sizeof(*rd));
  if (!dir || !dir[0])
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, NULL, -1, -1, NULL, -1,
                         "results: no output directory");
  size_t len = strlen(dir);
  while (len > 1 && dir[len - 1] == '/')
    --len;
  if (len >= PATH_CAP - 64)
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, dir, -1, -1, NULL, -1,
                         "output directory '%s': path too long (limit %d characters)", dir,
                         PATH_CAP - 64);
  memcpy(rd->target, dir, len);
  rd->target[len] = 0;
  /* parent and name of D */
  char parent[PATH_CAP], base[PATH_CAP];
  const char *slash = strrchr(rd->target, '/');
  if (!slash) {
    snprintf(parent, sizeof parent, ".");
    snprintf(base, sizeof base, "%s", rd->target);
  } else {
    snprintf(parent, sizeof parent, "%.*s", slash == rd->target ? 1 : (int)(slash - rd->target),
             rd->target);
    snprintf(base, sizeof base, "%s", slash + 1);
  }
  int sibling = strcmp(base, ".") != 0 && strcmp(base, "..") != 0 && base[0];
  if (sibling && strcmp(parent, ".") != 0 && jaw_mkdir_p(parent) != 0)
    return jaw_error_set(err, JAW_STATUS_ERR_IO, dir, -1, -1, NULL, -1,
                         "cannot create output directory '%s': %s", dir, strerror(errno));
  struct stat sd, sp;
  if (stat(rd->target, &sd) == 0) {
    if (!S_ISDIR(sd.st_mode))
      return jaw_error_set(err, JAW_STATUS_ERR_IO, dir, -1, -1, NULL, -1,
                           "output directory '%s' is not a directory", dir);
    /* a mount point cannot be renamed: stage inside it */
    if (sibling && (stat(parent, &sp) != 0 || sp.st_dev != sd.st_dev)) sibling = 0;
  }
  rd->removed = cleanup_dead(rd, sibling ? parent : "", base, &rd->restored);
  if (sibling) {
    if ((size_t)snprintf(rd->stage, sizeof rd->stage, "%s/.%s.stage.%ld", parent, base,
                         (long)getpid()) < sizeof rd->stage &&
        (size_t)snprintf(rd->aside, sizeof rd->aside, "%s/.%s.old.%ld", parent, base,
                         (long)getpid()) < sizeof rd->aside &&
        mkdir(rd->stage, 0755) == 0)
      return JAW_STATUS_OK;
  }
  rd->inner = 1;
  if (jaw_mkdir_p(rd->target) != 0 ||
      (size_t)snprintf(rd->stage, sizeof rd->stage, "%s/.jawsim.stage.%ld", rd->target,
                       (long)getpid()) >= sizeof rd->stage ||
      mkdir(rd->stage, 0755) != 0) {
    int e = errno;
    rd->stage[0] = 0;
    return jaw_error_set(err, JAW_STATUS_ERR_IO, dir, -1, -1, NULL, -1,
                         "cannot create output directory '%s': %s", dir, strerror(e));
  }
  return JAW_STATUS_OK;
}

/* Hard-link every entry of D that is not a result, and that the staging directory does not
 * hold (a file of the new set replaces D's file of that name), into the staging directory;
 * -1 when one cannot be (a directory, or link() failing): the inner commit is used instead. */
static int carry_user_files(const jaw_result_dir *rd) {
  DIR *d = opendir(rd->target);
  if (!d) return -1;
  int rc = 0;
  for (struct dirent *e; rc == 0 && (e = readdir(d));) {
    const char *n = e->d_name;
    if (!strcmp(n, ".") || !strcmp(n, "..") || jaw_result_name_is(n)) continue;
    char p[PATH_CAP], q[PATH_CAP];
    struct stat s, s2;
    if (join(p, rd->target, n) != 0 || join(q, rd->stage, n) != 0 || lstat(p, &s) != 0)
      rc = -1;
    else if (lstat(q, &s2) == 0)
      continue;
    else if (S_ISDIR(s.st_mode) || link(p, q) != 0)
      rc = -1;
  }
  closedir(d);
  return rc;
}

jaw_status jaw_result_dir_commit(jaw_result_dir *rd, jaw_error *err) {
  if (!rd->stage[0])
    return jaw_error_set(err, JAW_STATUS_ERR_INVALID, rd->target, -1, -1, NULL, -1,
                         "results '%s': nothing staged", rd->target);
  jaw_status st = JAW_STATUS_OK;
  struct stat sd;
  if (rd->inner) {
    st = commit_inner(rd, err);
  } else if (lstat(rd->target, &sd) != 0 && errno == ENOENT) {
    if (do_rename(rd->stage, rd->target) != 0)
      st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                         "cannot commit the results to '%s': %s", rd->target, strerror(errno));
    else
      rd->stage[0] = 0;
  } else if (!S_ISDIR(sd.st_mode)) {
    st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                       "output directory '%s' is no longer a directory", rd->target);
  } else if (carry_user_files(rd) != 0) {
    st = commit_inner(rd, err);
  } else {
    chmod(rd->stage, sd.st_mode & 07777);
    if (do_exchange(rd->stage, rd->target) == 0) {
      clean_old(rd->stage, rd->target); /* the previous result, now at the staging path */
      rd->stage[0] = 0;
    } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
      /* no RENAME_EXCHANGE here: D aside, the staging directory in its place */
      const char *old = rd->aside;
      if (do_rename(rd->target, old) != 0) {
        st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                           "cannot commit the results to '%s': %s", rd->target, strerror(errno));
      } else if (do_rename(rd->stage, rd->target) != 0) {
        int e = errno;
        rename(old, rd->target);
        st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                           "cannot commit the results to '%s': %s; the previous results are "
                           "unchanged",
                           rd->target, strerror(e));
      } else {
        clean_old(old, rd->target);
        rd->stage[0] = 0;
      }
    } else {
      st = jaw_error_set(err, JAW_STATUS_ERR_IO, rd->target, -1, -1, NULL, -1,
                         "cannot commit the results to '%s': %s; the previous results are "
                         "unchanged",
                         rd->target, strerror(errno));
    }
  }
  jaw_result_dir_abort(rd);
  return st;
}

void jaw_result_dir_abort(jaw_result_dir *rd) {
  if (!rd->stage[0]) return;
  DIR *d = opendir(rd->stage);
  for (struct dirent *e; d && (e = readdir(d));) {
    char p[PATH_CAP];
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && join(p, rd->stage, e->d_name) == 0)
      unlink(p); /* the run's files, and links to D's own files */
  }
  if (d) closedir(d);
  rmdir(rd->stage);
  rd->stage[0] = 0;
}
