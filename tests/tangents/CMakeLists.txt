# Tangent frames: synthetic meshes with known answers, and the exporters' own
# tangents in ../shared/data/gltf (skips while the glTF importer is missing).
furbake_test(test_tangents SOURCES test_tangents.c LIBS furbake::bake)
furbake_test(test_tangents_gltf SOURCES test_tangents_gltf.c LIBS furbake::bake)
