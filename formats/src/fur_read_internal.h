/* fur_read_internal.h — what the reader's files share: the asset object, the chunks this
 * version knows and the passes fur__parse runs over them, in order (fur_read.c lists them). */
#ifndef FUR_READ_INTERNAL_H
#define FUR_READ_INTERNAL_H

#include "fur/fur.h"
#include "fur_internal.h"

struct fur_asset {
    const uint8_t *bytes;
    uint64_t size;
    void *owned;     /* free on close, or NULL */
    uint16_t minor;
    uint32_t chunk_count;
    fur_chunk_info *chunks;
    fur_view view;
    /* fur_open_file(_into): the file is read into fill (= bytes) as the checks go. */
    int fd;
    uint8_t *fill;
    fur_clip *clips;       /* ANIM, laid out by the reader */
    fur_channel *channels;
    fur_fin *fins;         /* 2.3, an empty FINS: the fins the reader derived */
    float *normals, *tangents; /* 2.3, compact VNRM / VTAN: unpacked by the reader */
    /* Opened for a look only (fur_inspect_file_asset): the vertex chunks the checksum pass scans
     * and the texels are read through a block of scratch (fur_scan.c), compact VNRM / VTAN and
     * derived fins checked a block at a time (fur_layout.c); none of them is held. */
    int lean;
};

/* A fuzzing build ignores checksum mismatches so mutated inputs reach the layout
 * checks behind them (the fuzzer cannot forge XXH64); never in a real build. */
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
#define CHECKSUM_BAD(computed, stored) ((void)(computed), (void)(stored), 0)
#else
#define CHECKSUM_BAD(computed, stored) ((computed) != (stored))
#endif

/* The chunks this version knows (fur_table.c): their type and whether a file must hold them. */
typedef struct fur__known_chunk {
    uint32_t type;
    int required;
} fur__known_chunk;
#define FUR__KNOWN_COUNT 19
extern const fur__known_chunk fur__known[FUR__KNOWN_COUNT];
/* fur__known's index of type, or -1 for a chunk this version does not know. */
int fur__known_index(uint32_t type);

/* What the checksum pass (fur_scan.c) needs from PARM and what it found per chunk. */
typedef struct fur__scan_counts {
    uint64_t V, T, W, E; /* from PARM, when its checksum and size were right */
    int valid;
} fur__scan_counts;

typedef struct fur__chunk_check {
    int io_error;  /* reading from the file failed (-1) or found it shorter (1) */
    int checksum_ok;
    int scanned;   /* the scan ran over the whole chunk */
    int scan_ok;   /* ... and found every index in range, every vertex record right */
    float lo[3], hi[3]; /* VPOS: the positions' min and max */
} fur__chunk_check;

/* The checksum pass's block: 48 KiB. */
#define FUR__SCAN_BLOCK (48u << 10)
/* fur_read.c: reads [off, off + len) of fd into dst; 0, -1 on a read error, 1 when the file ends early. */
int fur__read_at(int fd, uint8_t *dst, uint64_t off, uint64_t len);
/* fur_read.c: reads [off, off + len) of the file into the buffer when the asset is read from a
 * file descriptor (a no-op otherwise); 0 on success, -1 on a read error, 1 when the file ends
 * early: it shrank after its size was taken. */
int fur__fill_range(const fur_asset *a, uint64_t off, uint64_t len);
/* fur_read.c: the error of a failed fur__fill_range (rc), naming what was being read (may be NULL). */
fur_result fur__read_error(int rc, const char *name, const char *what, fur_error *err);

/* fur_table.c: magic, header, chunk table and padding, then the passes below. On failure the
 * caller frees a. */
fur_result fur__parse(fur_asset *a, const char *name, fur_error *err);

/* fur_scan.c: every chunk's checksum, and for the index and vertex chunks (with counts n) the
 * scan of their records, in one pass; large files on two threads. results[i] is chunks[i]'s;
 * order is scratch of count entries. */
void fur__check_all_chunks(const fur_asset *d, uint64_t file_size, const fur_chunk_info *chunks,
                           uint32_t count, const fur__scan_counts *n, fur__chunk_check *results, uint32_t *order);

/* fur_layout.c: the layouts of the chunks this version knows (by_known[k]: fur__known[k]'s chunk
 * or NULL, by_known_check[k] its checksum pass result), and the view pointed into them. */
fur_result fur__check_layouts(fur_asset *a, const char *name, const fur_chunk_info *by_known[],
                              const fur__chunk_check *by_known_check[], fur_error *err);
/* fur_layout.c: checks a texture chunk (want_format, or alt_format where not 0) and fills t with
 * pointers into it. */
fur_result fur__check_texture(const char *name, const char *tag, const uint8_t *d, uint64_t size,
                              uint32_t want_format, uint32_t alt_format, fur_texture *t, fur_error *err);

/* fur_skin.c: 2.1's VJNT, VWGT, SKIN and ANIM (each may be NULL; they come together), the view's
 * skin and the clips laid out from ANIM. */
fur_result fur__check_skin(fur_asset *a, const char *name, const fur_chunk_info *vj, const fur_chunk_info *vw,
                           const fur_chunk_info *sk, const fur_chunk_info *an, uint64_t V, fur_error *err);

#endif
