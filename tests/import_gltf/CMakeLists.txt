# glTF importer and GLB exporter tests. The tests read the files' JSON on their
# own with cJSON, so expected numbers never come from the importer.
find_package(cJSON REQUIRED CONFIG)

furbake_test(test_gltf_data SOURCES test_gltf_data.c LIBS furbake::bake cjson)
furbake_test(test_gltf_invalid SOURCES test_gltf_invalid.c LIBS furbake::bake cjson)
furbake_test(test_gltf_synthetic SOURCES test_gltf_synthetic.c LIBS furbake::bake cjson)
furbake_test(test_gltf_skin SOURCES test_gltf_skin.c LIBS furbake::bake cjson)
furbake_test(test_gltf_fox SOURCES test_gltf_fox.c LIBS furbake::bake furbake::formats cjson)
