// gltf_bridge.cpp — tinygltf and Draco behind the C view in gltf_doc.h.
//
// The only file that compiles tinygltf's implementation. It converts a
// tinygltf::Model into plain C structs and decodes Draco bufferViews; every
// check on what the file says happens in import_gltf.c. Every exception is
// caught and returned as a result code.
//
// Draco: tinygltf 2.7's TINYGLTF_ENABLE_DRACO path (ParseDracoExtension)
// trusts the file: it indexes bufferViews, buffers and accessors with
// unchecked numbers from the JSON, reads the bufferView without checking it
// against its buffer, dereferences a null attribute when an id is not in the
// Draco stream, converts up to 255 components into a 4-element stack array,
// truncates indices to the accessor's type and copies a byte stride that does
// not match the converted data. On untrusted files that is out-of-bounds reads
// and writes, so it stays off; import_gltf.c checks the extension and calls
// bake__gltf_draco_decode() below on a checked byte range (libdraco.a).
//
// Images: TINYGLTF_NO_STB_IMAGE (we decode with OpenImageIO, on the C side)
// and TINYGLTF_NO_EXTERNAL_IMAGE (the C side reads external images, so a
// missing or broken image never fails the mesh and skip_images reads nothing).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

#include "gltf_doc.h"
#include "core.h"

#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

static_assert(sizeof(int) == 4, "gltf_doc.h hands out tinygltf's int arrays as int");

namespace {

struct Holder {
    tinygltf::Model model;
    std::vector<bake__gltf_buffer> buffers;
    std::vector<bake__gltf_view> views;
    std::vector<bake__gltf_accessor> accessors;
    std::vector<std::vector<bake__gltf_attribute>> attributes; // per primitive
    std::vector<std::vector<bake__gltf_primitive>> primitives; // per mesh
    std::vector<bake__gltf_mesh> meshes;
    std::vector<bake__gltf_node> nodes;
    std::vector<bake__gltf_scene> scenes;
    std::vector<bake__gltf_skin> skins;
    std::vector<std::vector<bake__gltf_anim_channel>> channels; // per animation
    std::vector<std::vector<bake__gltf_anim_sampler>> samplers; // per animation
    std::vector<bake__gltf_animation> animations;
    std::vector<bake__gltf_material> materials;
    std::vector<int64_t> texture_sources;
    std::vector<bake__gltf_image> images;
    std::vector<const char *> extensions_used;
    std::vector<const char *> extensions_required;
    bake__gltf_doc doc;
};

// tinygltf's image callback. A data: URI image arrives decoded from base64: we
// keep its bytes for the C side. An image in a bufferView arrives as a pointer
// tinygltf computed without checking the view against its buffer, so we do not
// touch it: the C side slices the bufferView itself.
bool keep_image_bytes(tinygltf::Image *image, const int, std::string *, std::string *, int, int,
                      const unsigned char *bytes, int size, void *)
{
    if (image->bufferView >= 0 || !bytes || size <= 0)
        return true;
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

uint32_t components_of(int type, int *is_matrix)
{
    *is_matrix = 0;
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: *is_matrix = 1; return 4;
    case TINYGLTF_TYPE_MAT3: *is_matrix = 1; return 9;
    case TINYGLTF_TYPE_MAT4: *is_matrix = 1; return 16;
    default: return 0;
    }
}

// tinygltf appends "\n" to its messages and may join several; one line for ours.
std::string one_line(std::string s)
{
    for (char &c : s)
        if (c == '\n' || c == '\r')
            c = ' ';
    while (!s.empty() && s.back() == ' ')
        s.pop_back();
    return s;
}

void convert(Holder &h)
{
    tinygltf::Model &m = h.model;
    for (const auto &b : m.buffers)
        h.buffers.push_back({b.data.data(), b.data.size(), b.uri.c_str()});
    for (const auto &v : m.bufferViews)
        h.views.push_back({v.buffer, v.byteOffset, v.byteLength, v.byteStride});
    for (const auto &a : m.accessors) {
        bake__gltf_accessor c{};
        c.view = a.bufferView;
        c.offset = a.byteOffset;
        c.component_type = a.componentType;
        c.components = components_of(a.type, &c.is_matrix);
        c.normalized = a.normalized;
        c.count = a.count;
        c.sparse = a.sparse.isSparse;
        c.sparse_count = a.sparse.count;
        c.sparse_indices_view = a.sparse.indices.bufferView;
        c.sparse_indices_offset = a.sparse.indices.byteOffset;
        c.sparse_indices_type = a.sparse.indices.componentType;
        c.sparse_values_view = a.sparse.values.bufferView;
        c.sparse_values_offset = a.sparse.values.byteOffset;
        h.accessors.push_back(c);
    }
    for (const auto &mesh : m.meshes) {
        std::vector<bake__gltf_primitive> prims;
        for (const auto &p : mesh.primitives) {
            std::vector<bake__gltf_attribute> attrs;
            for (const auto &kv : p.attributes)
                attrs.push_back({kv.first.c_str(), kv.second});
            h.attributes.push_back(std::move(attrs));
            const auto &stored = h.attributes.back();
            prims.push_back({stored.data(), (uint32_t)stored.size(), p.indices, p.material,
                             p.mode, (uint32_t)p.targets.size()});
        }
        h.primitives.push_back(std::move(prims));
    }
    for (size_t i = 0; i < m.meshes.size(); i++)
        h.meshes.push_back({m.meshes[i].name.c_str(), h.primitives[i].data(),
                            (uint32_t)h.primitives[i].size()});
    for (const auto &n : m.nodes) {
        bake__gltf_node c{};
        c.mesh = n.mesh;
        c.skin = n.skin;
        c.children = n.children.data();
        c.child_count = (uint32_t)n.children.size();
        c.matrix = n.matrix.data();
        c.matrix_len = (uint32_t)n.matrix.size();
        c.translation = n.translation.data();
        c.translation_len = (uint32_t)n.translation.size();
        c.rotation = n.rotation.data();
        c.rotation_len = (uint32_t)n.rotation.size();
        c.scale = n.scale.data();
        c.scale_len = (uint32_t)n.scale.size();
        h.nodes.push_back(c);
    }
    for (const auto &s : m.scenes)
        h.scenes.push_back({s.nodes.data(), (uint32_t)s.nodes.size()});
    for (const auto &sk : m.skins)
        h.skins.push_back({sk.inverseBindMatrices, sk.joints.data(), (uint32_t)sk.joints.size()});
    for (const auto &an : m.animations) {
        std::vector<bake__gltf_anim_channel> ch;
        for (const auto &c : an.channels)
            ch.push_back({c.sampler, c.target_node, c.target_path.c_str()});
        std::vector<bake__gltf_anim_sampler> sa;
        for (const auto &s : an.samplers)
            sa.push_back({s.input, s.output, s.interpolation.c_str()});
        h.channels.push_back(std::move(ch));
        h.samplers.push_back(std::move(sa));
    }
    for (size_t i = 0; i < m.animations.size(); i++)
        h.animations.push_back({m.animations[i].name.c_str(), h.channels[i].data(),
                                (uint32_t)h.channels[i].size(), h.samplers[i].data(),
                                (uint32_t)h.samplers[i].size()});
    for (const auto &mat : m.materials) {
        const auto &pbr = mat.pbrMetallicRoughness;
        h.materials.push_back({mat.name.c_str(), pbr.baseColorFactor.data(),
                               (uint32_t)pbr.baseColorFactor.size(), pbr.baseColorTexture.index,
                               pbr.baseColorTexture.texCoord});
    }
    for (const auto &t : m.textures)
        h.texture_sources.push_back(t.source);
    for (const auto &img : m.images)
        h.images.push_back({img.uri.c_str(), img.name.c_str(), img.mimeType.c_str(),
                            img.bufferView, img.image.empty() ? nullptr : img.image.data(),
                            img.image.size()});
    for (const auto &e : m.extensionsUsed)
        h.extensions_used.push_back(e.c_str());
    for (const auto &e : m.extensionsRequired)
        h.extensions_required.push_back(e.c_str());

    bake__gltf_doc &d = h.doc;
    d = bake__gltf_doc{};
    d.buffers = h.buffers.data();
    d.buffer_count = (uint32_t)h.buffers.size();
    d.views = h.views.data();
    d.view_count = (uint32_t)h.views.size();
    d.accessors = h.accessors.data();
    d.accessor_count = (uint32_t)h.accessors.size();
    d.meshes = h.meshes.data();
    d.mesh_count = (uint32_t)h.meshes.size();
    d.nodes = h.nodes.data();
    d.node_count = (uint32_t)h.nodes.size();
    d.scenes = h.scenes.data();
    d.scene_count = (uint32_t)h.scenes.size();
    d.skins = h.skins.data();
    d.skin_count = (uint32_t)h.skins.size();
    d.animations = h.animations.data();
    d.animation_count = (uint32_t)h.animations.size();
    d.default_scene = m.defaultScene;
    d.materials = h.materials.data();
    d.material_count = (uint32_t)h.materials.size();
    d.texture_sources = h.texture_sources.data();
    d.texture_count = (uint32_t)h.texture_sources.size();
    d.images = h.images.data();
    d.image_count = (uint32_t)h.images.size();
    d.extensions_used = h.extensions_used.data();
    d.extensions_used_count = (uint32_t)h.extensions_used.size();
    d.extensions_required = h.extensions_required.data();
    d.extensions_required_count = (uint32_t)h.extensions_required.size();
    d.impl_ = &h;
}

// tinygltf's file access, replaced: every external buffer is read through the
// C side's callback (the import's resolver: by default asset_ref.h's rule). tinygltf joins
// the uri to the base folder we give it, "" here, so the path it passes is
// the decoded uri itself; it also tries ".", which FileExists never lets it
// reach.
struct FileAccess {
    bake__gltf_read_fn read;
    void *user;
    bake_error err;
    bool failed = false;
};

bool fs_exists(const std::string &, void *) { return true; }
std::string fs_expand(const std::string &p, void *) { return p; }
bool fs_write(std::string *err, const std::string &, const std::vector<unsigned char> &, void *)
{
    if (err)
        *err = "writing is not allowed";
    return false;
}
bool fs_read(std::vector<unsigned char> *out, std::string *err, const std::string &uri, void *u)
{
    FileAccess *fa = static_cast<FileAccess *>(u);
    if (fa->failed)
        return false;
    if (uri.find('\0') != std::string::npos) {
        bake__error_set(&fa->err, BAKE_ERR_DATA, "a buffer uri holds a %%00 (NUL) escape");
        fa->failed = true;
        return false;
    }
    const uint8_t *data = nullptr;
    size_t size = 0;
    if (fa->read(fa->user, uri.c_str(), &data, &size, &fa->err) != BAKE_OK) {
        fa->failed = true;
        if (err)
            *err = "refused";
        return false;
    }
    // the bytes stay the C side's: tinygltf keeps its own copy (it checks the size). Reserved
    // first and marked for huge pages (alloc.c: first-touching 4 KiB pages is most of the
    // copy's cost, about 3.5 ms a MiB against 0.2 on 2 MiB pages), then copied in once.
    out->clear();
    out->reserve(size);
    bake__huge_hint(out->data(), size);
    out->assign(data, data + size);
    return true;
}

bake_result io_or_format(const std::string &msg)
{
    // tinygltf reports missing or unreadable external buffers with these words.
    if (msg.find("File not found") != std::string::npos ||
        msg.find("File read error") != std::string::npos ||
        msg.find("File is empty") != std::string::npos)
        return BAKE_ERR_IO;
    return BAKE_ERR_FORMAT;
}

} // namespace

extern "C" bake_result bake__gltf_doc_load(const uint8_t *bytes, size_t size, int binary,
                                          bake__gltf_read_fn read, void *read_user,
                                          const char *name, bake__gltf_doc **out,
                                          bake_error *err)
{
    *out = nullptr;
    if (size > UINT32_MAX)
        return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: larger than 4 GiB", name);
    try {
        std::unique_ptr<Holder> h(new Holder());
        tinygltf::TinyGLTF loader;
        loader.SetImageLoader(keep_image_bytes, nullptr);
        FileAccess fa;
        fa.read = read;
        fa.user = read_user;
        tinygltf::FsCallbacks fs{};
        fs.FileExists = fs_exists;
        fs.ExpandFilePath = fs_expand;
        fs.ReadWholeFile = fs_read;
        fs.WriteWholeFile = fs_write;
        fs.user_data = &fa;
        loader.SetFsCallbacks(fs);
        std::string terr, twarn;
        bool ok = binary ? loader.LoadBinaryFromMemory(&h->model, &terr, &twarn, bytes,
                                                       (unsigned)size, "")
                         : loader.LoadASCIIFromString(&h->model, &terr, &twarn,
                                                      (const char *)bytes, (unsigned)size, "");
        if (fa.failed) {
            // our words, not tinygltf's ("File read error : ..."); the message
            // names the file and the reference already
            if (err)
                *err = fa.err;
            return fa.err.code;
        }
        if (!ok) {
            std::string msg = one_line(terr.empty() ? twarn : terr);
            if (msg.empty())
                msg = "not a valid glTF file";
            return bake__error_set(err, io_or_format(msg), "%s: %s", name, msg.c_str());
        }
        convert(*h);
        *out = &h.release()->doc;
        return BAKE_OK;
    } catch (const std::bad_alloc &) {
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    } catch (const std::exception &e) {
        // tinygltf raises from std containers on some malformed input (e.g. a
        // GLB buffer of byteLength 0); that is the file's fault, not ours.
        return bake__error_set(err, BAKE_ERR_FORMAT, "%s: malformed glTF: %s", name, e.what());
    } catch (...) {
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: glTF reader failed", name);
    }
}

extern "C" void bake__gltf_doc_free(bake__gltf_doc *doc)
{
    if (doc)
        delete static_cast<Holder *>(doc->impl_);
}

extern "C" void bake__gltf_draco_mesh_free(bake__gltf_draco_mesh *m)
{
    if (!m)
        return;
    bake_free(m->faces);
    for (uint32_t i = 0; m->attributes && i < m->attribute_count; i++)
        bake_free(m->attributes[i].values);
    bake_free(m->attributes);
    *m = bake__gltf_draco_mesh{};
}

extern "C" bake_result bake__gltf_draco_decode(const uint8_t *data, size_t size,
                                              const uint32_t *ids, uint32_t id_count,
                                              const char *name, bake__gltf_draco_mesh *out,
                                              bake_error *err)
{
    *out = bake__gltf_draco_mesh{};
    try {
        draco::DecoderBuffer buffer;
        buffer.Init(reinterpret_cast<const char *>(data), size);
        auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
        if (!type.ok() || type.value() != draco::TRIANGULAR_MESH)
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: not a Draco triangle mesh", name);
        draco::Decoder decoder;
        auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
        if (!decoded.ok())
            return bake__error_set(err, BAKE_ERR_FORMAT, "%s: Draco: %s", name,
                                  decoded.status().error_msg());
        std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
        if (mesh->num_points() > BAKE_MAX_VERTICES || mesh->num_faces() > UINT32_MAX / 3)
            return bake__error_set(err, BAKE_ERR_UNSUPPORTED, "%s: Draco mesh too large", name);
        out->point_count = mesh->num_points();
        out->face_count = mesh->num_faces();
        out->faces = (uint32_t *)bake__malloc(bake__mul_size(out->face_count, 3 * sizeof(uint32_t)));
        out->attributes = (bake__gltf_draco_attribute *)bake__calloc(id_count, sizeof *out->attributes);
        if (!out->faces || !out->attributes) {
            bake__gltf_draco_mesh_free(out);
            return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
        }
        out->attribute_count = id_count;
        for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f) {
            const draco::Mesh::Face &face = mesh->face(f);
            for (int k = 0; k < 3; k++)
                out->faces[3 * f.value() + k] = face[k].value();
        }
        for (uint32_t a = 0; a < id_count; a++) {
            const draco::PointAttribute *pa = mesh->GetAttributeByUniqueId(ids[a]);
            if (!pa) {
                bake__gltf_draco_mesh_free(out);
                return bake__error_set(err, BAKE_ERR_DATA, "%s: Draco stream has no attribute %u",
                                      name, ids[a]);
            }
            const uint32_t nc = pa->num_components();
            if (nc == 0 || nc > 4) {
                bake__gltf_draco_mesh_free(out);
                return bake__error_set(err, BAKE_ERR_UNSUPPORTED,
                                      "%s: Draco attribute %u has %u components", name, ids[a], nc);
            }
            bake__gltf_draco_attribute *o = &out->attributes[a];
            o->unique_id = ids[a];
            o->components = nc;
            o->values = (float *)bake__malloc(
                bake__mul_size(bake__mul_size(out->point_count, nc), sizeof(float)));
            if (!o->values) {
                bake__gltf_draco_mesh_free(out);
                return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
            }
            for (draco::PointIndex p(0); p < mesh->num_points(); ++p)
                if (!pa->ConvertValue<float>(pa->mapped_index(p), (int8_t)nc,
                                                   o->values + (size_t)p.value() * nc)) {
                    bake__gltf_draco_mesh_free(out);
                    return bake__error_set(err, BAKE_ERR_DATA,
                                          "%s: Draco attribute %u: value %u cannot be read",
                                          name, ids[a], p.value());
                }
        }
        return BAKE_OK;
    } catch (const std::bad_alloc &) {
        bake__gltf_draco_mesh_free(out);
        return bake__error_set(err, BAKE_ERR_NOMEM, "%s: out of memory", name);
    } catch (const std::exception &e) {
        bake__gltf_draco_mesh_free(out);
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: Draco decoder failed: %s", name,
                              e.what());
    } catch (...) {
        bake__gltf_draco_mesh_free(out);
        return bake__error_set(err, BAKE_ERR_INTERNAL, "%s: Draco decoder failed", name);
    }
}
