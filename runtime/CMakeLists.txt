# runtime/: the lean GL runtime (furrt_); formats + OpenGL via libepoxy + cglm. Arrives with the runtime issue.
