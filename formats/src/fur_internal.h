/* fur_internal.h — byte helpers shared by the reader and the writer. */
#ifndef FUR_INTERNAL_H
#define FUR_INTERNAL_H

#include "fur/fur.h"

#include <string.h>

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the .fur reader hands out pointers to little-endian data: big-endian hosts are not supported"
#endif

static inline uint16_t fur_rd16(const uint8_t *p) { uint16_t v; memcpy(&v, p, 2); return v; }
static inline uint32_t fur_rd32(const uint8_t *p) { uint32_t v; memcpy(&v, p, 4); return v; }
static inline uint64_t fur_rd64(const uint8_t *p) { uint64_t v; memcpy(&v, p, 8); return v; }
static inline void fur_wr16(uint8_t *p, uint16_t v) { memcpy(p, &v, 2); }
static inline void fur_wr32(uint8_t *p, uint32_t v) { memcpy(p, &v, 4); }
static inline void fur_wr64(uint8_t *p, uint64_t v) { memcpy(p, &v, 8); }
/* One chunk-table entry (FORMAT.md "Chunk table") from its 32 bytes at e. */
static inline void fur_read_table_entry(const uint8_t *e, fur_chunk_info *c)
{
    c->type = fur_rd32(e);
    c->flags = fur_rd32(e + 4);
    c->offset = fur_rd64(e + 8);
    c->size = fur_rd64(e + 16);
    c->checksum = fur_rd64(e + 24);
    c->known = 0;
}

static inline uint64_t fur_align64(uint64_t x) { return (x + 63u) & ~(uint64_t)63u; }

/* fur_open_regular (fur/file.h) with the reader's messages: FUR_ERR_IO naming path and
 * what it is when it is no regular file or cannot be opened; *size from fstat (fur_file.c). */
fur_result fur_open_input(const char *path, int *fd, uint64_t *size, fur_error *err);
/* err (if not NULL) set to code and a printf-formatted message, cut as fur/message.h says;
 * returns code (fur_result.c). */
fur_result fur_set_error(fur_error *err, fur_result code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* A buffer for a whole file's bytes: 64-byte aligned, at least size bytes (NULL when out of
 * memory or too large); free() frees it. Large ones ask for transparent huge pages. */
void *fur_buffer_alloc(uint64_t size);

/* fur_open_file_into on a regular file the caller has open (fd stays the caller's) and whose
 * size it has taken: the same checks, reading into buffer (64-byte aligned, size bytes). */
fur_result fur_open_fd_into(int fd, const char *path, uint64_t size, void *buffer, fur_asset **out,
                            fur_error *err);
/* The same, opened lean (fur_read_internal.h: what fur_inspect_file_asset hands out). */
fur_result fur_open_fd_lean(int fd, const char *path, uint64_t size, void *buffer, fur_asset **out,
                            fur_error *err);

/* Tests only: called by fur_open_file / fur_open_file_into right after the
 * file's size is taken (to truncate the file there). NULL in every program. */
extern void (*fur_test_hook_after_size)(int fd, const char *path);

/* The output file's block writer (fur_blocks.c): blocks of up to FUR_BLOCK_SIZE bytes written
 * on a thread of their own, around the page cache (O_DIRECT) where the filesystem takes it.
 * Offsets and sizes of blocks are multiples of FUR_BLOCK_ALIGN except for a last block's
 * size. While it is open only it writes to fd. */
#define FUR_BLOCK_SIZE (4u * 1024 * 1024)
#define FUR_BLOCK_ALIGN 4096u
typedef struct fur_blocks fur_blocks;
/* NULL when out of memory (write yourself then). */
fur_blocks *fur_blocks_open(int fd);
/* The buffer to fill next, FUR_BLOCK_SIZE bytes (waits until it has been written). */
uint8_t *fur_blocks_next(fur_blocks *b);
/* Hands the buffer fur_blocks_next gave over: n bytes for offset at. 0, or the errno of a
 * failed write (a failure may show only at fur_blocks_close). */
int fur_blocks_put(fur_blocks *b, uint64_t n, uint64_t at);
/* Waits for every write, drops O_DIRECT from fd, frees: 0 or the first failure's errno
 * (ENOSPC where a write wrote nothing). NULL is a no-op. */
int fur_blocks_close(fur_blocks *b);

/* Streaming checksum for the writer. */
typedef struct fur_hasher {
    _Alignas(8) unsigned char state[96]; /* XXH64_state_t (88 bytes), opaque here */
} fur_hasher;
void fur_hasher_reset(fur_hasher *h);
void fur_hasher_update(fur_hasher *h, const void *data, size_t size);
uint64_t fur_hasher_digest(const fur_hasher *h);

#endif
