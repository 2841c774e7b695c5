/* fur/fur.h — the .fur asset container: reader and writer (C11 on libc and POSIX: threads, for
 * checking large files on two cores, POSIX file calls for the atomic writer, and on Linux a
 * huge-page hint (madvise) for whole-file buffers; xxHash compiled inline from its header).
 *
 * The byte layout is formats/FORMAT.md. This header is the whole API of the container (beside
 * it, fur/file.h and fur/message.h hold what furbake's libraries and tools share):
 *
 *   Reading.  fur_open_file() reads a file into memory it owns (no mapping: a
 *   file truncated while it loads is reported as FUR_ERR_TRUNCATED, never a
 *   SIGBUS), fur_open_memory() reads a block you hold, fur_open_file_into()
 *   reads a file into a buffer you hold. All three check everything before they hand out a pointer: the header and
 *   its checksum, the chunk table (bounds, order, alignment, overlap), every
 *   chunk's checksum, and for the chunks of this version their sizes, counts,
 *   index ranges and texture levels. THE READER IS SAFE ON UNTRUSTED BYTES:
 *   whatever the input, it returns an error or an asset whose every pointer
 *   and index lies inside the file. It is fuzzed (tests/fuzz, fuzz_fur_reader.c; its
 *   corpus replays in every build) and every truncation and bit flip of a sample asset
 *   is tried (tests/formats).
 *   fur_asset_view() then gives typed pointers straight into the asset's bytes.
 *
 *   Writing.  fur_writer_create(), fur_writer_add() per chunk, then
 *   fur_writer_commit(): the file is written to a temporary file beside the
 *   target and renamed over it, so an interrupted write never leaves a partial
 *   .fur and never destroys the previous one. fur_writer_abort() discards.
 *
 *   Output files.  fur_outfile_*(): that same atomic write for any file (the
 *   writer uses it; so do every output of furbake and furview).
 *
 * Nothing here allocates behind your back except the fur_asset / fur_writer
 * objects themselves, freed by fur_close() / fur_writer_commit()/abort().
 * The header compiles as C and as C++.
 */
#ifndef FUR_FUR_H
#define FUR_FUR_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FUR_VERSION_MAJOR 2
#define FUR_VERSION_MINOR 3
#define FUR_HEADER_SIZE 64u
#define FUR_TABLE_ENTRY_SIZE 32u
#define FUR_CHUNK_ALIGN 64u
#define FUR_MAX_CHUNKS 1024u        /* more is no asset of ours: refuse before allocating */
#define FUR_MAX_TEXTURE_SIDE 16384u /* GL 3.3 drivers offer no larger textures */
#define FUR_MAX_FIN_SEGMENTS 64u
/* VNRM normals and VTAN tangents (xyz) are unit length within this (FORMAT.md). */
#define FUR_UNIT_TOLERANCE 1e-3f
#define FUR_MAX_JOINTS 65535u       /* VJNT indices are u16 */
#define FUR_MAX_CLIP_NAME 1024u

typedef enum fur_result {
    FUR_OK = 0,
    FUR_ERR_IO,        /* the file cannot be opened, read or written */
    FUR_ERR_TRUNCATED, /* shorter than its header, table or a chunk says */
    FUR_ERR_MAGIC,     /* not a .fur file */
    FUR_ERR_VERSION,   /* a major version this reader does not know */
    FUR_ERR_HEADER,    /* a header field or the header checksum is wrong */
    FUR_ERR_TABLE,     /* the chunk table: checksum, bounds, order, alignment, duplicates */
    FUR_ERR_CHECKSUM,  /* a chunk's bytes do not match its checksum */
    FUR_ERR_REQUIRED,  /* an unknown chunk type is flagged required */
    FUR_ERR_MISSING,   /* a chunk this version requires is absent */
    FUR_ERR_LAYOUT,    /* a chunk's size or contents disagree with its layout */
    FUR_ERR_NOMEM,     /* out of memory */
    FUR_ERR_ARGUMENT,  /* the caller passed an invalid argument */
    FUR_RESULT_COUNT_
} fur_result;

/* Stable lower-case name ("truncated", "checksum", ...). */
const char *fur_result_name(fur_result r);

typedef struct fur_error {
    fur_result code;
    char message[256]; /* names the file and the chunk / element at fault */
} fur_error;

#define FUR_FOURCC(a, b, c, d) \
    ((uint32_t)(uint8_t)(a) | ((uint32_t)(uint8_t)(b) << 8) | ((uint32_t)(uint8_t)(c) << 16) | \
     ((uint32_t)(uint8_t)(d) << 24))

enum {
    FUR_CHUNK_PARM = FUR_FOURCC('P', 'A', 'R', 'M'),
    FUR_CHUNK_VPOS = FUR_FOURCC('V', 'P', 'O', 'S'),
    FUR_CHUNK_VNRM = FUR_FOURCC('V', 'N', 'R', 'M'),
    FUR_CHUNK_VTAN = FUR_FOURCC('V', 'T', 'A', 'N'),
    FUR_CHUNK_VUVF = FUR_FOURCC('V', 'U', 'V', 'F'),
    FUR_CHUNK_VUVM = FUR_FOURCC('V', 'U', 'V', 'M'),
    FUR_CHUNK_TIDX = FUR_FOURCC('T', 'I', 'D', 'X'),
    FUR_CHUNK_WELD = FUR_FOURCC('W', 'E', 'L', 'D'),
    FUR_CHUNK_EDGE = FUR_FOURCC('E', 'D', 'G', 'E'),
    FUR_CHUNK_FINS = FUR_FOURCC('F', 'I', 'N', 'S'),
    FUR_CHUNK_HAIR = FUR_FOURCC('H', 'A', 'I', 'R'),
    FUR_CHUNK_BASE = FUR_FOURCC('B', 'A', 'S', 'E'),
    FUR_CHUNK_META = FUR_FOURCC('M', 'E', 'T', 'A'),
    /* 2.1: skinning and animation clips (optional) */
    FUR_CHUNK_VJNT = FUR_FOURCC('V', 'J', 'N', 'T'),
    FUR_CHUNK_VWGT = FUR_FOURCC('V', 'W', 'G', 'T'),
    FUR_CHUNK_SKIN = FUR_FOURCC('S', 'K', 'I', 'N'),
    FUR_CHUNK_ANIM = FUR_FOURCC('A', 'N', 'I', 'M'),
    /* 2.2: the groom (optional) */
    FUR_CHUNK_GROM = FUR_FOURCC('G', 'R', 'O', 'M'),
    FUR_CHUNK_GSHP = FUR_FOURCC('G', 'S', 'H', 'P')
};

enum { FUR_CHUNK_REQUIRED = 1u << 0 };

/* PARM (FORMAT.md), 128 bytes. */
typedef struct fur_params {
    uint32_t vertex_count, triangle_count, welded_count, edge_count, fin_count, fin_segments;
    float hair_length, hair_radius, density, length_variation, taper;
    uint32_t seed;
    float bounds_min[3], bounds_max[3];
    uint32_t flags;
    uint8_t reserved[52];
} fur_params;
enum { FUR_PARAMS_NONMANIFOLD_FINS = 1u << 0 };

#define FUR_NO_FACE 0xFFFFFFFFu
typedef struct fur_edge {
    uint32_t v0, v1, f0, f1;
} fur_edge;

/* A fin names its edge and the edge's two vertices as face f0 has them; its face normals,
 * length and UVs follow from EDGE, TIDX, VPOS and VUVF (FORMAT.md "FINS entries"). */
enum { FUR_FIN_BOUNDARY = 1u << 0, FUR_FIN_NONMANIFOLD = 1u << 1 };
typedef struct fur_fin {
    uint32_t edge, va, vb, flags;
} fur_fin;

/* Texel formats (FORMAT.md "Textures"). 2.3 added the block-compressed ones: 4x4 texel
 * blocks, ceil(w/4) * ceil(h/4) of them per level, rows of blocks from v = 0 upwards.
 * RGTC2 (BC5, GL_COMPRESSED_RG_RGTC2, core in GL 3.0): 16 bytes a block, for HAIR;
 * BC1 (DXT1 without alpha, GL_COMPRESSED_SRGB_S3TC_DXT1_EXT): 8 bytes a block, for BASE. */
enum { FUR_TEXTURE_RG8 = 1, FUR_TEXTURE_RGBA8 = 2, FUR_TEXTURE_RGTC2 = 3, FUR_TEXTURE_BC1 = 4 };
#define FUR_MAX_LEVELS 15
typedef struct fur_texture {
    uint32_t width, height, levels, format;
    const uint8_t *level_data[FUR_MAX_LEVELS]; /* into the asset's bytes */
    uint64_t level_size[FUR_MAX_LEVELS];
} fur_texture;

/* SKIN joint records (FORMAT.md "SKIN"), 176 bytes, parents before children. The joint's rest
 * world matrix is world(parent) * base * T * R * S (world(parent) = identity for a root), its
 * skinning matrix world * inverse_bind (inverse_bind: the inverse of the rest world matrix, since
 * VPOS holds the rest pose). Matrices are column-major; rotation is x, y, z, w. */
#define FUR_NO_PARENT (-1)
typedef struct fur_joint {
    int32_t parent; /* < this joint's index, or FUR_NO_PARENT */
    uint32_t reserved;
    float translation[3], rotation[4], scale[3];
    float base[16];
    float inverse_bind[16];
} fur_joint;

/* ANIM clips, as the reader lays them out (the bytes are FORMAT.md "ANIM"). */
enum { FUR_ANIM_TRANSLATION = 1, FUR_ANIM_ROTATION = 2, FUR_ANIM_SCALE = 3 };
enum { FUR_INTERP_LINEAR = 0, FUR_INTERP_STEP = 1, FUR_INTERP_CUBICSPLINE = 2 };
typedef struct fur_channel {
    uint32_t joint;         /* < joint_count */
    uint32_t path;          /* FUR_ANIM_*: 3 floats per value (translation, scale), 4 (rotation) */
    uint32_t interpolation; /* FUR_INTERP_* */
    uint32_t key_count;     /* >= 1 */
    const float *times;     /* key_count, >= 0, strictly increasing, <= the clip's duration */
    const float *values;    /* key_count values; CUBICSPLINE: in-tangent, value, out-tangent per key */
} fur_channel;
typedef struct fur_clip {
    const char *name;       /* UTF-8, not NUL-terminated: name_size bytes */
    uint32_t name_size;
    float duration;         /* seconds, >= every channel's last key time */
    uint32_t channel_count; /* >= 1 */
    const fur_channel *channels;
} fur_clip;

/* GSHP (FORMAT.md "GSHP"), 64 bytes: the strand shape the runtime draws. */
typedef struct fur_shape {
    float clump_size;     /* world units between clump centres; 0: no clumps */
    float clump;          /* 0..1: how far the tips gather toward their clump's centre */
    float curl;           /* turns per hair length L (0..16); 0: no curl */
    float curl_radius;    /* world units (0..L) */
    float undercoat_density, undercoat_length; /* the undercoat's scales (0, 0: none); in HAIR already */
    float uv_per_world;   /* fur UV units per world unit (area-weighted median): converts clump_size */
    uint32_t flags;       /* 0 */
    uint8_t reserved[32]; /* zero */
} fur_shape;

/* Compile-time checks that the structs are the file's bytes. */
#ifndef __cplusplus
_Static_assert(sizeof(fur_params) == 128, "PARM is 128 bytes");
_Static_assert(sizeof(fur_edge) == 16, "EDGE entries are 16 bytes");
_Static_assert(sizeof(fur_fin) == 16, "FINS entries are 16 bytes");
_Static_assert(sizeof(fur_joint) == 176, "SKIN joints are 176 bytes");
_Static_assert(sizeof(fur_shape) == 64, "GSHP is 64 bytes");
#endif

typedef struct fur_chunk_info {
    uint32_t type, flags;
    uint64_t offset, size, checksum;
    int known; /* a type of this version */
} fur_chunk_info;

typedef struct fur_asset fur_asset;

/* Typed pointers into an opened asset (valid until fur_close). Optional chunks are NULL. Always in
 * the f32 / 16-byte layouts: a compact VNRM or VTAN, or an empty FINS (2.3), points at arrays the
 * reader unpacked or derived, which the asset owns. */
typedef struct fur_view {
    const fur_params *params;
    const float *positions, *normals, *tangents, *fur_uv, *mesh_uv; /* mesh_uv: NULL when VUVM is absent (= fur_uv) */
    const uint32_t *triangles, *weld;
    const fur_edge *edges;
    const fur_fin *fins;
    fur_texture hair, base;
    const char *meta; /* not NUL-terminated: meta_size bytes */
    uint64_t meta_size;
    /* 2.1, skinned assets (NULL / 0 when absent; VJNT, VWGT and SKIN come together). */
    const uint16_t *vertex_joints;  /* VJNT: 4 per vertex, each < joint_count */
    const float *vertex_weights;    /* VWGT: 4 per vertex, each in [0,1], summing to 1 */
    uint32_t joint_count;
    const fur_joint *joints;        /* SKIN */
    uint32_t clip_count;
    const fur_clip *clips;          /* ANIM (arrays the asset owns, pointing into its bytes) */
    /* 2.2, groomed assets (zero / NULL when absent; GROM and GSHP come together). */
    fur_texture groom;              /* GROM: RG8, HAIR's level-0 size or (2.3) 1x1, 1 level; levels 0 when absent */
    const fur_shape *shape;         /* GSHP */
} fur_view;

enum {
    FUR_OPEN_NO_COPY = 1u << 0 /* fur_open_memory: keep pointers into the caller's block (it must outlive the asset) */
};

fur_result fur_open_file(const char *path, fur_asset **out, fur_error *err);
fur_result fur_open_memory(const void *data, size_t size, unsigned flags, const char *name,
                           fur_asset **out, fur_error *err);
/* Reads the file into buffer (64-byte aligned, at least the file's size; the
 * caller keeps it alive while the asset lives and frees it after fur_close) and
 * checks it as it reads: each 64 KiB block is hashed and scanned while it is
 * still in cache, on two threads for large files. For loaders with a staging
 * buffer of their own (a pooled buffer, a mapped GL buffer): no mapping, and
 * the same checks as fur_open_file. */
fur_result fur_open_file_into(const char *path, void *buffer, size_t capacity, fur_asset **out,
                              fur_error *err);
void fur_close(fur_asset *asset);

const fur_view *fur_asset_view(const fur_asset *asset);
uint32_t fur_asset_chunk_count(const fur_asset *asset);
const fur_chunk_info *fur_asset_chunk(const fur_asset *asset, uint32_t i);
uint16_t fur_asset_minor_version(const fur_asset *asset);
/* The whole file's bytes (the reader's copy, or the caller's block under FUR_OPEN_NO_COPY). */
const uint8_t *fur_asset_bytes(const fur_asset *asset, uint64_t *size);

/* Inspection for tools (furbake info): what a file says about itself, even when
 * it is broken. The verdict is the full open's: the file is read once, into one
 * buffer of its size, with the checks of fur_open_file_into (a whole asset then
 * needs nothing more: every chunk's checksum matched). A broken one is read
 * again as it is, judged by fur_open_memory on those bytes, and looked at
 * leniently: the header, as much of the table as lies inside the file, each
 * chunk's bounds and checksum on its own. Never hands out chunk pointers. */
enum { FUR_CHUNK_OK = 0, FUR_CHUNK_BAD_CHECKSUM, FUR_CHUNK_OUT_OF_BOUNDS };
typedef struct fur_inspection {
    fur_result verdict;          /* what fur_open would say */
    fur_error verdict_error;
    uint64_t actual_size;        /* bytes in the file */
    int header_read;             /* the header (64 bytes, right magic) was there to read */
    uint16_t major, minor;
    uint64_t file_size;          /* as the header says */
    uint32_t chunk_count;        /* entries read (those inside the file) */
    fur_chunk_info *chunks;
    int *chunk_status;           /* FUR_CHUNK_OK / _BAD_CHECKSUM / _OUT_OF_BOUNDS */
    fur_params params;           /* when a PARM chunk of the right size was found, else zero */
    int has_params;
    char *meta;                  /* META as a NUL-terminated copy, or NULL */
} fur_inspection;

fur_result fur_inspect_file(const char *path, fur_inspection *out, fur_error *err);
/* The same, and where the asset is whole (verdict FUR_OK) and asset is not NULL, *asset is it,
 * read once for both (else NULL; fur_close frees it). Opened for a look, not to draw: every check
 * of fur_open_file ran, but the per-vertex chunks, the texels and the fins of an empty FINS (2.3)
 * were checked a block at a time as they were read and are not held: the view's positions,
 * normals, tangents, fur_uv, the textures' level_data and (derived) fins are NULL; its params,
 * triangles, weld, edges, mesh_uv, the textures' sizes, formats and levels, the skin, clips,
 * groom shape and META are there. */
fur_result fur_inspect_file_asset(const char *path, fur_inspection *out, fur_asset **asset, fur_error *err);
void fur_inspection_free(fur_inspection *in);

/* "VPOS" for a type; buf must hold 5 bytes. */
const char *fur_fourcc_str(uint32_t type, char buf[5]);

/* XXH64 (seed 0) as the format uses it. */
uint64_t fur_checksum(const void *data, size_t size);

/* --- writer ------------------------------------------------------------- */
typedef struct fur_writer fur_writer;

fur_result fur_writer_create(const char *path, fur_writer **out, fur_error *err);
/* Adds a chunk; data is copied. Types must be unique. */
fur_result fur_writer_add(fur_writer *w, uint32_t type, uint32_t flags, const void *data,
                          uint64_t size, fur_error *err);
/* Adds a chunk in pieces: begin, then append any number of times. */
fur_result fur_writer_begin_chunk(fur_writer *w, uint32_t type, uint32_t flags, fur_error *err);
fur_result fur_writer_append(fur_writer *w, const void *data, uint64_t size, fur_error *err);
/* Writes the file atomically and frees the writer (also on failure). */
fur_result fur_writer_commit(fur_writer *w, fur_error *err);
void fur_writer_abort(fur_writer *w);

/* The writer's file is a fur_outfile (below): what is said there holds for it. */

/* --- output files: the one atomic write of every furbake tool ----------------
 *
 * fur_outfile_open() makes a temporary file in the target's folder; the bytes go
 * to it (fur_outfile_write / _pwrite, or fur_outfile_stream's FILE*, or the
 * descriptor itself); fur_outfile_commit() checks that every write succeeded,
 * fsyncs, and renames it over the target, then frees; fur_outfile_abort()
 * discards. The target thus holds its old bytes or all the new ones, never a part
 * and never an empty file, and any failure (a full disk, EFBIG, a failed fsync,
 * close or rename) is FUR_ERR_IO with the target's name and strerror. An
 * existing target is replaced, not written through: a symbolic link is replaced
 * by the file, a FIFO or device is never opened. The new file's mode is 0666
 * less the umask.
 *
 * Writing. Writes in order (each at or a little after the end so far; the gap reads
 * as zeros) are gathered: the first 4 KiB stay in memory until commit (a header
 * written last patches them there), the rest goes out in blocks of 4 MiB on a thread
 * of the outfile's own, around the page cache (O_DIRECT) where the filesystem takes
 * it, so a large file costs about what the disk takes and the first read after it
 * reads the disk. Other writes (backwards past the first 4 KiB, far ahead) and
 * fur_outfile_stream end the gathering: the rest is written as it comes. A failed
 * write may show at a later call or at commit, never later than that.
 *
 * Temporary files. Where the folder's filesystem has O_TMPFILE (ext4, xfs, btrfs,
 * tmpfs) the file has no name until commit: a process ended in any way, SIGKILL
 * included, leaves nothing. Commit names it ".NAME.tmp-XXXXXX" and renames it
 * over NAME with every catchable signal blocked (pthread_sigmask) for those two
 * calls. Elsewhere, or with the environment variable FURBAKE_OUTFILE_NAMED=1 (for
 * tests), the file is ".NAME.tmp-XXXXXX" from the start, and a signal that ends
 * the process leaves it. Either way the writer holds flock(LOCK_EX) on it while
 * it lives, and every fur_outfile_open() first removes the ".NAME.tmp-*" beside
 * its target (older versions wrote ".NAME.tmp-PID-XXXXXX") that no process holds
 * locked: a killed writer's, never a live one's, however long that one is paused
 * or in whatever PID namespace it runs. The library installs no signal handler
 * and keeps no process-wide state. */
typedef struct fur_outfile fur_outfile;

fur_result fur_outfile_open(const char *path, fur_outfile **out, fur_error *err);
/* Sequential writes, or writes at an offset (the file grows as needed). */
fur_result fur_outfile_write(fur_outfile *f, const void *data, size_t size, fur_error *err);
fur_result fur_outfile_pwrite(fur_outfile *f, const void *data, uint64_t size, uint64_t at,
                              fur_error *err);
/* The descriptor (for fstat, fchmod and the like: bytes written by the calls above may be
 * in memory until commit), and the target's path as given. */
int fur_outfile_fd(const fur_outfile *f);
const char *fur_outfile_path(const fur_outfile *f);
/* A stdio stream onto the file (fprintf); commit flushes it and checks it. Use it
 * or the calls above, not both. NULL when out of memory. */
FILE *fur_outfile_stream(fur_outfile *f);
/* Checks, fsyncs, renames over the target and frees (also on failure). */
fur_result fur_outfile_commit(fur_outfile *f, fur_error *err);
void fur_outfile_abort(fur_outfile *f);
/* open, write, commit: a whole file from memory. */
fur_result fur_outfile_write_all(const char *path, const void *data, size_t size, fur_error *err);

/* The fins an empty FINS chunk stands for (2.3, FORMAT.md "FINS entries"): fin i on edge i, va and
 * vb the ends of the first side (corners c, c + 1 of face f0, c = 0, 1, 2) that welds to the edge's
 * v0 and v1, va at v0's, flags boundary where f1 is FUR_NO_FACE. Every index must be in range.
 * Returns NULL, or why edge *edge_at_fault has no fin. A writer leaves FINS empty only where its
 * fins are exactly these. */
const char *fur_fins_derive(const fur_edge *edges, uint64_t E, const uint32_t *tidx, const uint32_t *weld,
                            fur_fin *out, uint64_t *edge_at_fault);

/* Bytes of one width x height level in format (FUR_TEXTURE_*); 0 for an unknown format. */
uint64_t fur_texture_level_bytes(uint32_t format, uint32_t width, uint32_t height);
/* Decodes one level as FORMAT.md "Textures" defines the block formats: RGTC2 into RG8
 * (2 bytes a texel), BC1 into RGBA8 (alpha 255); dst holds width * height texels, rows as
 * stored. For a GL without the compressed format, and for tools that read texels. Returns 0,
 * or -1 for a format that is not block-compressed. */
int fur_texture_decode(uint32_t format, uint32_t width, uint32_t height, const uint8_t *src, uint8_t *dst);
/* The eight values of a BC4 block with end points r0, r1 (FORMAT.md "Block-compressed formats"),
 * as the decoder reads them: the one palette an encoder must fit against. */
void fur_bc4_palette(unsigned r0, unsigned r1, unsigned pal[8]);

/* The texture chunk bytes for levels given as pointers (FORMAT.md "Textures"): header,
 * level table, 16-aligned level data. Returns the size; writes only when out is not NULL. */
uint64_t fur_texture_encode(uint32_t width, uint32_t height, uint32_t levels, uint32_t format,
                            const uint8_t *const *level_data, uint8_t *out);

/* The same chunk streamed into a writer as the next chunk (type, flags), levels read
 * from level_data without a copy: what a baker calls for HAIR and BASE. */
fur_result fur_writer_add_texture(fur_writer *w, uint32_t type, uint32_t flags, uint32_t width,
                                  uint32_t height, uint32_t levels, uint32_t format,
                                  const uint8_t *const *level_data, fur_error *err);

#ifdef __cplusplus
}
#endif
#endif /* FUR_FUR_H */
