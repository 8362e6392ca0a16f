// For emscripten's link (web/build.sh): the function the module imports of
// its own, env.progress, declared so that every other undefined symbol is an
// error. meshcoarsen.js gives the real one at instantiation.
mergeInto(LibraryManager.library, {
  progress: function () {
    return 0;
  },
});
