/*
 * Assimp's side of bench_io: imports a file with Assimp::Importer::ReadFile
 * and the flags aiProcess_JoinIdenticalVertices | aiProcess_Triangulate only,
 * and measures it with CLOCK_MONOTONIC.
 *
 * total_seconds is the whole ReadFile call. read_seconds is its first part,
 * up to the moment Assimp reports through its progress handler that the file
 * has been read completely (UpdateFileRead(size, size)); the rest of the call
 * is the scene preprocessing and the two post-processing steps. Installing a
 * progress handler changes neither the flags nor the work done. The Importer
 * is constructed before and destroyed (with its scene) after the timed part,
 * as bench_io does not time freeing its own meshes either.
 */
#include "assimp_import.h"

#include <assimp/Importer.hpp>
#include <assimp/ProgressHandler.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>

#include <cstdio>
#include <cstring>
#include <ctime>

namespace {

double now_seconds() {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

/* Records when the file has been read; the Importer owns and deletes it. */
class ReadDoneHandler : public Assimp::ProgressHandler {
 public:
  double read_done = 0;
  bool Update(float) override { return true; }
  void UpdateFileRead(int current, int total) override {
    if (read_done == 0 && total > 0 && current >= total) read_done = now_seconds();
  }
  void UpdatePostProcess(int, int) override {
    if (read_done == 0) read_done = now_seconds();
  }
};

}  // namespace

extern "C" int bench_assimp_import(const char *path, bench_assimp_result *result) {
  std::memset(result, 0, sizeof *result);
  try {
    Assimp::Importer importer;
    ReadDoneHandler *handler = new ReadDoneHandler;
    importer.SetProgressHandler(handler); /* the Importer takes ownership */
    double start = now_seconds();
    const aiScene *scene =
        importer.ReadFile(path, aiProcess_JoinIdenticalVertices | aiProcess_Triangulate);
    double end = now_seconds();
    if (!scene) {
      std::snprintf(result->error, sizeof result->error, "%s", importer.GetErrorString());
      return 0;
    }
    result->total_seconds = end - start;
    result->read_seconds = (handler->read_done > 0 ? handler->read_done : end) - start;
    result->meshes = scene->mNumMeshes;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
      result->vertices += scene->mMeshes[i]->mNumVertices;
      result->faces += scene->mMeshes[i]->mNumFaces;
    }
    result->ok = 1;
  } catch (const std::exception &e) {
    std::snprintf(result->error, sizeof result->error, "exception: %s", e.what());
  } catch (...) {
    std::snprintf(result->error, sizeof result->error, "unknown exception");
  }
  return result->ok;
}

extern "C" const char *bench_assimp_version(void) {
  static char text[64];
  std::snprintf(text, sizeof text, "%u.%u.%u", aiGetVersionMajor(), aiGetVersionMinor(),
                aiGetVersionPatch());
  return text;
}
