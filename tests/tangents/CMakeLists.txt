# Tangent frames: synthetic meshes with known answers, and the exporters' own
# tangents in ../shared/data/gltf (skips while the glTF importer is missing).
furbake_test(test_tangents SOURCES test_tangents.c LIBS furbake::bake)
furbake_test(test_tangents_gltf SOURCES test_tangents_gltf.c LIBS furbake::bake)
# The corner shares' arc cosine against the C library's, and their vector form against one at a time.
furbake_test(test_tangents_share SOURCES test_tangents_share.c LIBS bake_objects bake_headers_blocks)
