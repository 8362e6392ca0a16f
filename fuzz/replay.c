/*
 * Replays inputs through the fuzz entry point without libFuzzer: every file
 * named on the command line, and every file of every directory named (in
 * name order, not recursing), goes through LLVMFuzzerTestOneInput once. A
 * broken invariant or a sanitizer report ends the program; each file's name
 * is printed on stderr before it runs, so the last name printed is the
 * culprit. Used by the fuzz_replay_* tests over fuzz/corpus/.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int run_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "replay: cannot open %s\n", path);
    return 0;
  }
  size_t size = 0, capacity = 4096;
  uint8_t *data = (uint8_t *)malloc(capacity);
  while (data) {
    size_t got = fread(data + size, 1, capacity - size, f);
    size += got;
    if (size < capacity) break;
    uint8_t *grown = (uint8_t *)realloc(data, capacity * 2);
    if (!grown) {
      free(data);
      data = NULL;
      break;
    }
    data = grown;
    capacity *= 2;
  }
  int failed = ferror(f) || !data;
  fclose(f);
  if (failed) {
    free(data);
    fprintf(stderr, "replay: cannot read %s\n", path);
    return 0;
  }
  /* an exact-size copy, so that an over-read is caught by the sanitizers */
  uint8_t *exact = (uint8_t *)malloc(size ? size : 1);
  if (!exact) {
    free(data);
    fprintf(stderr, "replay: out of memory for %s\n", path);
    return 0;
  }
  if (size) memcpy(exact, data, size);
  free(data);
  fprintf(stderr, "%s\n", path);
  LLVMFuzzerTestOneInput(exact, size);
  free(exact);
  return 1;
}

static int compare_names(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Runs every regular file of `dir`; returns the count, -1 on error. */
static long run_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  char **names = NULL;
  size_t count = 0, capacity = 0;
  long done = 0;
  struct dirent *entry;
  while ((entry = readdir(d)) != NULL) {
    if (entry->d_name[0] == '.') continue;
    if (count == capacity) {
      size_t grown_capacity = capacity ? capacity * 2 : 64;
      char **grown = (char **)realloc(names, grown_capacity * sizeof *names);
      if (!grown) break;
      names = grown;
      capacity = grown_capacity;
    }
    size_t len = strlen(dir) + strlen(entry->d_name) + 2;
    names[count] = (char *)malloc(len);
    if (!names[count]) break;
    snprintf(names[count], len, "%s/%s", dir, entry->d_name);
    ++count;
  }
  closedir(d);
  if (count) qsort(names, count, sizeof *names, compare_names);
  for (size_t i = 0; i < count; ++i) {
    struct stat st;
    if (stat(names[i], &st) == 0 && S_ISREG(st.st_mode)) {
      if (!run_file(names[i]))
        done = -1;
      else if (done >= 0)
        ++done;
    }
    free(names[i]);
  }
  free(names);
  return done;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s FILE_OR_DIR...\n", argv[0]);
    return 2;
  }
  long total = 0;
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    struct stat st;
    if (stat(argv[i], &st) != 0) {
      fprintf(stderr, "replay: %s does not exist\n", argv[i]);
      status = 1;
      continue;
    }
    long n = S_ISDIR(st.st_mode) ? run_dir(argv[i]) : run_file(argv[i]) ? 1 : -1;
    if (n < 0)
      status = 1;
    else
      total += n;
  }
  printf("replay: %ld inputs, no invariant broken\n", total);
  if (total == 0) {
    fprintf(stderr, "replay: no input found\n");
    status = 1;
  }
  return status;
}
