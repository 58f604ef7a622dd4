/* Siconos's .dat text format for 2D frictional contact problems (reader and
 * writer), as frictionContact_printInFile and rollingFrictionContact_printInFile
 * of Siconos numerics write it and its stored test problems use it:
 *
 *   dimension                    2, or 3 for the rolling problem
 *   contact count nc
 *   the matrix W (NM_write_in_file): storage type, size0, size1, then
 *     0 dense:        "size0<TAB>size1", size0*size1 values in column-major order
 *     1 sparse block: nbblocks; if > 0: blocknumber0, blocknumber1, the
 *                     cumulative block sizes of rows and of columns,
 *                     filled1, filled2, index1_data (block row starts),
 *                     index2_data (block columns), then per block its number
 *                     and its values in column-major order
 *     2 sparse:       origin (1 triplet, 2 compressed column), a CSparse
 *                     banner line, "m-by-n, nzmax: .. nnz: .., 1-norm: .."
 *                     (triplet: "triplet: m-by-n, nzmax: .. nnz: .."), then
 *                     per column "col j : locations a to b" and one "i : value"
 *                     line per entry (triplet: "i j : value" lines)
 *   q   (size0 values), mu (nc values), and for dimension 3 mu_r (nc values)
 *
 * Everything after the last coefficient is ignored, as Siconos does (the
 * older stored files end with a line "1"). The reader reads the whole file
 * first, tokenises it with line numbers, bounds every count by the bytes left
 * (each value takes at least two), and never reads past the end. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/atomic_file.h"
#include "io/message.h"
#include "rollcd/problem.h"

/* Problems larger than this are refused before any allocation. */
#define MAX_FILE_BYTES ((size_t)1 << 31)
/* The dense writer refuses more rows than this: the file would hold
 * size^2 values of 33 bytes. */
#define MAX_DENSE_WRITE 8192
/* Siconos writes this banner before a CSparse matrix; its reader skips the
 * line but needs it there. */
#define CSPARSE_BANNER "CSparse Version 3.1.9, May 4, 2016.  Copyright (c) Timothy A. Davis, 2006-2016"

enum { TOKEN_CAPACITY = 64 };

typedef struct Reader {
    const char *name;
    const char *data;
    size_t size, pos;
    int line;                      /* line of data[pos] */
    char token[TOKEN_CAPACITY];    /* the last token, NUL-terminated */
    int token_line;
    char *message;
    size_t capacity;
} Reader;

static void set_message(char *message, size_t capacity, const char *format, ...) {
    va_list args;
    va_start(args, format);
    rcdMessage_Format(message, capacity, NULL, NULL, format, args);
    va_end(args);
}

/* "NAME:LINE: text", one line. */
static rcdStatus fail_at(Reader *rd, int line, const char *format, ...) {
    if (rd->message && rd->capacity > 0) {
        char text[256];
        va_list args;
        va_start(args, format);
        vsnprintf(text, sizeof text, format, args);
        va_end(args);
        set_message(rd->message, rd->capacity, "%s:%d: %s", rd->name, line, text);
    }
    return RCD_ERR_INVALID_ARGUMENT;
}

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

static void skip_space(Reader *rd) {
    while (rd->pos < rd->size && is_space(rd->data[rd->pos])) {
        if (rd->data[rd->pos] == '\n') rd->line++;
        rd->pos++;
    }
}

/* The token for messages: printable characters only. */
static const char *shown_token(Reader *rd) {
    for (char *p = rd->token; *p; p++)
        if ((unsigned char)*p < 0x20 || (unsigned char)*p >= 0x7f) *p = '?';
    return rd->token;
}

/* Reads the next whitespace-separated token; what names it in messages. */
static rcdStatus next_token(Reader *rd, const char *what) {
    skip_space(rd);
    /* At the end, name the last line that had something on it. */
    if (rd->pos >= rd->size) return fail_at(rd, rd->token_line, "unexpected end of file: expected %s", what);
    const size_t start = rd->pos;
    while (rd->pos < rd->size && !is_space(rd->data[rd->pos])) rd->pos++;
    const size_t length = rd->pos - start;
    rd->token_line = rd->line;
    if (length >= TOKEN_CAPACITY) {
        memcpy(rd->token, rd->data + start, 24);
        rd->token[24] = '\0';
        return fail_at(rd, rd->token_line, "expected %s, found '%s...' (too long)", what, shown_token(rd));
    }
    memcpy(rd->token, rd->data + start, length);
    rd->token[length] = '\0';
    /* A NUL would end the token early for the number parsers. */
    if (memchr(rd->data + start, '\0', length))
        return fail_at(rd, rd->token_line, "expected %s, found a NUL byte", what);
    return RCD_OK;
}

/* Bytes left to read: every further value needs at least one character and
 * one separator, which bounds any count before it is allocated. */
static int64_t values_left(const Reader *rd) { return (int64_t)((rd->size - rd->pos) / 2 + 1); }

static bool parse_int(const char *text, long long *out) {
    if (!*text) return false;
    char *end = NULL;
    errno = 0;
    const long long v = strtoll(text, &end, 10);
    if (errno != 0 || *end != '\0') return false;
    *out = v;
    return true;
}

static rcdStatus read_int(Reader *rd, const char *what, long long min, long long max, long long *out) {
    rcdStatus s = next_token(rd, what);
    if (s != RCD_OK) return s;
    long long v;
    if (!parse_int(rd->token, &v) || v < min || v > max)
        return fail_at(rd, rd->token_line, "expected %s (an integer in [%lld, %lld]), found '%s'", what, min, max,
                       shown_token(rd));
    *out = v;
    return RCD_OK;
}

static bool parse_double(const char *text, double *out) {
    if (!*text) return false;
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    if (*end != '\0' || isnan(v)) return false;
    /* ERANGE on underflow is harmless (a denormal or zero); on overflow the
     * value is infinite and refused by the callers that need finite ones. */
    *out = v;
    return true;
}

/* what[index]: a finite number, or a coefficient (>= 0, inf allowed). */
static rcdStatus read_number(Reader *rd, const char *what, int64_t index, bool coefficient, double *out) {
    char name[64];
    snprintf(name, sizeof name, "%s[%lld]", what, (long long)index);
    rcdStatus s = next_token(rd, name);
    if (s != RCD_OK) return s;
    const bool ok = parse_double(rd->token, out) && (coefficient ? *out >= 0.0 : isfinite(*out));
    if (!ok)
        return fail_at(rd, rd->token_line, "expected %s (%s), found '%s'", name,
                       coefficient ? "a number >= 0 or inf" : "a finite number", shown_token(rd));
    return RCD_OK;
}

static rcdStatus read_finite(Reader *rd, const char *what, int64_t index, double *out) {
    return read_number(rd, what, index, false, out);
}

static rcdStatus expect_literal(Reader *rd, const char *literal) {
    char what[48];
    snprintf(what, sizeof what, "'%s'", literal);
    rcdStatus s = next_token(rd, what);
    if (s != RCD_OK) return s;
    if (strcmp(rd->token, literal) != 0)
        return fail_at(rd, rd->token_line, "expected '%s', found '%s'", literal, shown_token(rd));
    return RCD_OK;
}

/* Growing arrays of matrix entries. */
typedef struct Entries {
    int64_t count, capacity;
    int *row, *col;
    double *value;
} Entries;

static void entries_free(Entries *e) {
    free(e->row);
    free(e->col);
    free(e->value);
    memset(e, 0, sizeof *e);
}

static rcdStatus entries_add(Entries *e, int row, int col, double value) {
    if (value == 0.0) return RCD_OK;
    if (e->count == e->capacity) {
        const int64_t capacity = e->capacity ? 2 * e->capacity : 1024;
        int *r = realloc(e->row, (size_t)capacity * sizeof *r);
        if (!r) return RCD_ERR_OUT_OF_MEMORY;
        e->row = r;
        int *c = realloc(e->col, (size_t)capacity * sizeof *c);
        if (!c) return RCD_ERR_OUT_OF_MEMORY;
        e->col = c;
        double *v = realloc(e->value, (size_t)capacity * sizeof *v);
        if (!v) return RCD_ERR_OUT_OF_MEMORY;
        e->value = v;
        e->capacity = capacity;
    }
    e->row[e->count] = row;
    e->col[e->count] = col;
    e->value[e->count] = value;
    e->count++;
    return RCD_OK;
}

static rcdStatus out_of_memory(Reader *rd) {
    set_message(rd->message, rd->capacity, "%s: out of memory", rd->name);
    return RCD_ERR_OUT_OF_MEMORY;
}

#define TRY(expr)                                                                \
    do {                                                                         \
        rcdStatus try_status_ = (expr);                                          \
        if (try_status_ != RCD_OK) return try_status_;                           \
    } while (0)

static rcdStatus read_dense(Reader *rd, int n, Entries *e) {
    long long v;
    TRY(read_int(rd, "the row count of the dense block", n, n, &v));
    TRY(read_int(rd, "the column count of the dense block", n, n, &v));
    const int64_t total = (int64_t)n * n;
    if (total > values_left(rd))
        return fail_at(rd, rd->line, "the file is too short for a dense %d x %d matrix", n, n);
    for (int64_t k = 0; k < total; k++) {
        double x;
        TRY(read_finite(rd, "W (dense, column-major)", k, &x));
        if (entries_add(e, (int)(k % n), (int)(k / n), x) != RCD_OK) return out_of_memory(rd);
    }
    return RCD_OK;
}

/* Cumulative block sizes: strictly increasing, ending at n. */
static rcdStatus read_block_sizes(Reader *rd, const char *what, long long count, int n, int *sizes) {
    for (long long i = 0; i < count; i++) {
        long long v;
        char name[64];
        snprintf(name, sizeof name, "%s[%lld]", what, i);
        TRY(read_int(rd, name, i == 0 ? 1 : sizes[i - 1] + 1, n, &v));
        sizes[i] = (int)v;
    }
    if (count > 0 && sizes[count - 1] != n)
        return fail_at(rd, rd->token_line, "%s ends at %d, not at the matrix size %d", what, sizes[count - 1], n);
    return RCD_OK;
}

static rcdStatus read_sparse_block(Reader *rd, int n, Entries *e) {
    long long nbblocks, rows, cols, filled1, filled2;
    TRY(read_int(rd, "the block count (nbblocks)", 0, INT_MAX, &nbblocks));
    if (nbblocks == 0) return RCD_OK;
    if (nbblocks > values_left(rd)) return fail_at(rd, rd->token_line, "the file is too short for %lld blocks", nbblocks);
    TRY(read_int(rd, "the block row count (blocknumber0)", 1, n, &rows));
    TRY(read_int(rd, "the block column count (blocknumber1)", 1, n, &cols));
    int *size0 = malloc((size_t)rows * sizeof *size0);
    int *size1 = malloc((size_t)cols * sizeof *size1);
    long long *index1 = malloc((size_t)(rows + 1) * sizeof *index1);
    long long *index2 = malloc((size_t)nbblocks * sizeof *index2);
    rcdStatus s = RCD_OK;
    if (!size0 || !size1 || !index1 || !index2) {
        s = out_of_memory(rd);
        goto done;
    }
    if ((s = read_block_sizes(rd, "blocksize0", rows, n, size0)) != RCD_OK) goto done;
    if ((s = read_block_sizes(rd, "blocksize1", cols, n, size1)) != RCD_OK) goto done;
    if ((s = read_int(rd, "filled1 (block rows + 1)", rows + 1, rows + 1, &filled1)) != RCD_OK) goto done;
    if ((s = read_int(rd, "filled2 (the block count)", nbblocks, nbblocks, &filled2)) != RCD_OK) goto done;
    for (long long i = 0; i <= rows; i++) {
        char name[64];
        snprintf(name, sizeof name, "index1_data[%lld]", i);
        /* Starts from 0, never decrease, and end at the block count. */
        const long long lo = i == 0 ? 0 : i == rows ? nbblocks : index1[i - 1];
        const long long hi = i == 0 ? 0 : nbblocks;
        if ((s = read_int(rd, name, lo, hi, &index1[i])) != RCD_OK) goto done;
    }
    for (long long k = 0; k < nbblocks; k++) {
        char name[64];
        snprintf(name, sizeof name, "index2_data[%lld]", k);
        if ((s = read_int(rd, name, 0, cols - 1, &index2[k])) != RCD_OK) goto done;
    }
    for (long long r = 0; r < rows; r++) {
        const int row0 = r == 0 ? 0 : size0[r - 1], nr = size0[r] - row0;
        for (long long b = index1[r]; b < index1[r + 1]; b++) {
            long long number;
            char name[64];
            snprintf(name, sizeof name, "the block number %lld", b);
            if ((s = read_int(rd, name, b, b, &number)) != RCD_OK) goto done;
            const long long c = index2[b];
            const int col0 = c == 0 ? 0 : size1[c - 1], ncol = size1[c] - col0;
            if ((int64_t)nr * ncol > values_left(rd)) {
                s = fail_at(rd, rd->token_line, "the file is too short for block %lld (%d x %d)", b, nr, ncol);
                goto done;
            }
            char block_name[64];
            snprintf(block_name, sizeof block_name, "the values of block %lld", b);
            for (int k = 0; k < nr * ncol; k++) {
                double x;
                if ((s = read_finite(rd, block_name, k, &x)) != RCD_OK) goto done;
                if (entries_add(e, row0 + k % nr, col0 + k / nr, x) != RCD_OK) {
                    s = out_of_memory(rd);
                    goto done;
                }
            }
        }
    }
done:
    free(size0);
    free(size1);
    free(index1);
    free(index2);
    return s;
}

/* The rest of the current line, which must be blank. */
static rcdStatus end_of_line(Reader *rd) {
    while (rd->pos < rd->size && rd->data[rd->pos] != '\n') {
        if (!is_space(rd->data[rd->pos])) return fail_at(rd, rd->line, "unexpected text after the sparse origin");
        rd->pos++;
    }
    if (rd->pos >= rd->size) return fail_at(rd, rd->line, "unexpected end of file: expected the CSparse banner");
    rd->pos++;
    rd->line++;
    return RCD_OK;
}

/* "M-by-N," (comma optional for the triplet header). */
static bool parse_shape(const char *text, long long *m, long long *n) {
    char buffer[TOKEN_CAPACITY];
    snprintf(buffer, sizeof buffer, "%s", text);
    size_t length = strlen(buffer);
    if (length > 0 && buffer[length - 1] == ',') buffer[--length] = '\0';
    char *by = strstr(buffer, "-by-");
    if (!by) return false;
    *by = '\0';
    return parse_int(buffer, m) && parse_int(by + 4, n);
}

static rcdStatus read_sparse(Reader *rd, int n, Entries *e) {
    long long origin;
    TRY(read_int(rd, "the sparse origin (1 triplet, 2 compressed column)", 0, 4, &origin));
    if (origin != 1 && origin != 2)
        return fail_at(rd, rd->token_line, "sparse origin %lld is not supported (1 triplet, 2 compressed column)",
                       origin);
    TRY(end_of_line(rd));
    /* The banner line is Siconos's copy of cs_print's; only its word counts. */
    const int banner_line = rd->line;
    TRY(next_token(rd, "the CSparse banner"));
    if (rd->token_line != banner_line || strcmp(rd->token, "CSparse") != 0)
        return fail_at(rd, rd->token_line, "expected the CSparse banner, found '%s'", shown_token(rd));
    while (rd->pos < rd->size && rd->data[rd->pos] != '\n') rd->pos++;
    const bool triplet = origin == 1;
    if (triplet) TRY(expect_literal(rd, "triplet:"));
    TRY(next_token(rd, "the matrix shape 'M-by-N,'"));
    long long m, cols, nzmax, nnz;
    if (!parse_shape(rd->token, &m, &cols) || m != n || cols != n)
        return fail_at(rd, rd->token_line, "expected the shape %d-by-%d, found '%s'", n, n, shown_token(rd));
    TRY(expect_literal(rd, "nzmax:"));
    TRY(read_int(rd, "nzmax", 0, LLONG_MAX, &nzmax));
    TRY(expect_literal(rd, "nnz:"));
    TRY(next_token(rd, "the entry count (nnz)"));
    size_t length = strlen(rd->token);
    if (!triplet && length > 0 && rd->token[length - 1] == ',') rd->token[length - 1] = '\0';
    if (!parse_int(rd->token, &nnz) || nnz < 0)
        return fail_at(rd, rd->token_line, "expected the entry count (nnz), found '%s'", shown_token(rd));
    if (nnz > values_left(rd)) return fail_at(rd, rd->token_line, "the file is too short for %lld entries", nnz);
    if (!triplet) {
        double norm;
        TRY(expect_literal(rd, "1-norm:"));
        TRY(next_token(rd, "the 1-norm"));
        if (!parse_double(rd->token, &norm))
            return fail_at(rd, rd->token_line, "expected the 1-norm (a number), found '%s'", shown_token(rd));
        long long p = 0;
        for (long long j = 0; j < n; j++) {
            long long column, first, last;
            TRY(expect_literal(rd, "col"));
            TRY(read_int(rd, "the column number", j, j, &column));
            TRY(expect_literal(rd, ":"));
            TRY(expect_literal(rd, "locations"));
            TRY(read_int(rd, "the first location", p, p, &first));
            TRY(expect_literal(rd, "to"));
            TRY(read_int(rd, "the last location", p - 1, nnz - 1, &last));
            for (; p <= last; p++) {
                long long row;
                double x;
                TRY(read_int(rd, "the row index", 0, n - 1, &row));
                TRY(expect_literal(rd, ":"));
                TRY(read_finite(rd, "W (sparse entry)", p, &x));
                if (entries_add(e, (int)row, (int)j, x) != RCD_OK) return out_of_memory(rd);
            }
        }
        if (p != nnz) return fail_at(rd, rd->token_line, "the columns hold %lld entries, not nnz = %lld", p, nnz);
    } else {
        for (long long p = 0; p < nnz; p++) {
            long long row, col;
            double x;
            TRY(read_int(rd, "the row index", 0, n - 1, &row));
            TRY(read_int(rd, "the column index", 0, n - 1, &col));
            TRY(expect_literal(rd, ":"));
            TRY(read_finite(rd, "W (triplet entry)", p, &x));
            if (entries_add(e, (int)row, (int)col, x) != RCD_OK) return out_of_memory(rd);
        }
    }
    return RCD_OK;
}

static rcdStatus read_problem(Reader *rd, rcdFrictionProblem *p) {
    long long dimension, nc, storage, size0, size1;
    TRY(next_token(rd, "the dimension"));
    if (!parse_int(rd->token, &dimension) || (dimension != 2 && dimension != 3))
        return fail_at(rd, rd->token_line,
                       "dimension '%s' is not supported (2: FrictionContactProblem 2D, 3: "
                       "RollingFrictionContactProblem 2D)",
                       shown_token(rd));
    TRY(read_int(rd, "the number of contacts", 0, RCD_PROBLEM_MAX_CONTACTS, &nc));
    if (nc > values_left(rd)) return fail_at(rd, rd->token_line, "the file is too short for %lld contacts", nc);
    const int n = (int)(dimension * nc);
    TRY(read_int(rd, "the storage type (0 dense, 1 sparse block, 2 sparse)", 0, 2, &storage));
    TRY(read_int(rd, "the row count (size0 = dimension x contacts)", n, n, &size0));
    TRY(read_int(rd, "the column count (size1 = dimension x contacts)", n, n, &size1));
    p->dimension = (int)dimension;
    p->contact_count = (int)nc;
    p->storage = (rcdMatrixStorage)storage;

    Entries e = {0};
    rcdStatus s = storage == 0 ? read_dense(rd, n, &e) : storage == 1 ? read_sparse_block(rd, n, &e)
                                                                       : read_sparse(rd, n, &e);
    if (s == RCD_OK) {
        s = rcdBlockMatrix_FromEntries(p->dimension, p->contact_count, e.count, e.row, e.col, e.value, &p->W);
        if (s != RCD_OK) s = out_of_memory(rd);
    }
    entries_free(&e);
    if (s != RCD_OK) return s;

    if ((int64_t)n + (dimension == 3 ? 2 : 1) * nc > values_left(rd))
        return fail_at(rd, rd->line, "unexpected end of file: expected q (%d values) and mu (%lld values)", n, nc);
    p->q = malloc((size_t)(n > 0 ? n : 1) * sizeof *p->q);
    p->mu = malloc((size_t)(nc > 0 ? nc : 1) * sizeof *p->mu);
    if (dimension == 3) p->mu_r = malloc((size_t)(nc > 0 ? nc : 1) * sizeof *p->mu_r);
    if (!p->q || !p->mu || (dimension == 3 && !p->mu_r)) return out_of_memory(rd);
    for (int i = 0; i < n; i++) TRY(read_finite(rd, "q", i, &p->q[i]));
    for (int c = 0; c < nc; c++) TRY(read_number(rd, "mu", c, true, &p->mu[c]));
    if (dimension == 3)
        for (int c = 0; c < nc; c++) TRY(read_number(rd, "mu_r", c, true, &p->mu_r[c]));
    return RCD_OK;
}

rcdStatus rcdFrictionProblem_ReadMemory(const char *name, const void *data, size_t size, rcdFrictionProblem *out,
                                        char *message, size_t capacity) {
    if (message && capacity > 0) message[0] = '\0';
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    if (!data && size > 0) return RCD_ERR_INVALID_ARGUMENT;
    Reader rd = {.name = name ? name : "(memory)", .data = data, .size = size, .line = 1, .token_line = 1,
                 .message = message, .capacity = capacity};
    rcdStatus s = read_problem(&rd, out);
    if (s == RCD_OK && rcdFrictionProblem_Validate(out) != RCD_OK)
        s = fail_at(&rd, rd.line, "inconsistent problem");
    if (s != RCD_OK) rcdFrictionProblem_Free(out);
    return s;
}

rcdStatus rcdFrictionProblem_Read(const char *path, rcdFrictionProblem *out, char *message, size_t capacity) {
    if (message && capacity > 0) message[0] = '\0';
    if (!path || !out) return RCD_ERR_INVALID_ARGUMENT;
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (!f) {
        set_message(message, capacity, "%s: cannot open: %s", path, strerror(errno));
        return RCD_ERR_INVALID_ARGUMENT;
    }
    size_t size = 0, cap = 0;
    char *data = NULL;
    rcdStatus s = RCD_OK;
    for (;;) {
        if (size == cap) {
            if (cap >= MAX_FILE_BYTES) {
                set_message(message, capacity, "%s: larger than %zu bytes", path, (size_t)MAX_FILE_BYTES);
                s = RCD_ERR_INVALID_ARGUMENT;
                break;
            }
            const size_t grown_cap = cap ? 2 * cap : (size_t)1 << 16;
            char *grown = realloc(data, grown_cap);
            if (!grown) {
                set_message(message, capacity, "%s: out of memory", path);
                s = RCD_ERR_OUT_OF_MEMORY;
                break;
            }
            data = grown;
            cap = grown_cap;
        }
        const size_t got = fread(data + size, 1, cap - size, f);
        if (got == 0) {
            if (ferror(f)) {
                set_message(message, capacity, "%s: cannot read: %s", path, strerror(errno));
                s = RCD_ERR_INVALID_ARGUMENT;
            }
            break;
        }
        size += got;
    }
    fclose(f);
    if (s == RCD_OK) s = rcdFrictionProblem_ReadMemory(path, data, size, out, message, capacity);
    free(data);
    return s;
}

/* ------------------------------------------------------------------ writer */

/* Siconos's own number format: 25 significant digits, more than the 17 a
 * double needs, so a value survives the round trip exactly. */
static void write_vector(FILE *f, const double *x, int64_t n) {
    for (int64_t i = 0; i < n; i++) fprintf(f, "%32.24e ", x[i]);
    fputc('\n', f);
}

static void write_dense(FILE *f, const rcdFrictionProblem *p, double *dense, int n) {
    const int d = p->dimension, dd = d * d;
    const rcdBlockMatrix *W = &p->W;
    for (int br = 0; br < p->contact_count; br++)
        for (int64_t b = W->row_start[br]; b < W->row_start[br + 1]; b++)
            for (int i = 0; i < d; i++)
                for (int j = 0; j < d; j++)
                    dense[(int64_t)(W->block_column[b] * d + j) * n + br * d + i] = W->values[b * dd + i * d + j];
    fprintf(f, "%d\t%d\n", n, n);
    for (int64_t k = 0; k < (int64_t)n * n; k++) {
        fprintf(f, "%32.24e ", dense[k]);
        if ((k + 1) % n == 0) fputc('\n', f);
    }
}

static void write_sparse_block(FILE *f, const rcdFrictionProblem *p) {
    const int d = p->dimension, dd = d * d, nc = p->contact_count;
    const rcdBlockMatrix *W = &p->W;
    const int64_t blocks = rcdBlockMatrix_BlockCount(W);
    fprintf(f, "%lld\n", (long long)blocks);
    if (blocks == 0) return;
    fprintf(f, "%d\n%d\n", nc, nc);
    for (int pass = 0; pass < 2; pass++) {
        for (int c = 0; c < nc; c++) fprintf(f, "%d\t", (c + 1) * d);
        fputc('\n', f);
    }
    fprintf(f, "%lld\n%lld\n", (long long)nc + 1, (long long)blocks);
    for (int c = 0; c <= nc; c++) fprintf(f, "%lld\t", (long long)W->row_start[c]);
    fputc('\n', f);
    for (int64_t b = 0; b < blocks; b++) fprintf(f, "%d\t", W->block_column[b]);
    fputc('\n', f);
    for (int64_t b = 0; b < blocks; b++) {
        fprintf(f, "%lld\n", (long long)b);
        for (int j = 0; j < d; j++)
            for (int i = 0; i < d; i++) fprintf(f, "%32.24e\n", W->values[b * dd + i * d + j]);
    }
}

/* Compressed column from the block rows; values printed with 17 digits,
 * not cs_print's 6, so that nothing is lost (Siconos reads any format). */
static rcdStatus write_sparse(FILE *f, const rcdFrictionProblem *p, int n) {
    const int d = p->dimension, dd = d * d;
    const rcdBlockMatrix *W = &p->W;
    const int64_t nnz = rcdBlockMatrix_BlockCount(W) * dd;
    int64_t *start = calloc((size_t)n + 1, sizeof *start);
    int64_t *fill = malloc(((size_t)n + 1) * sizeof *fill);
    int *row = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *row);
    double *value = malloc((size_t)(nnz > 0 ? nnz : 1) * sizeof *value);
    double *column_sum = calloc((size_t)n + 1, sizeof *column_sum);
    rcdStatus s = RCD_ERR_OUT_OF_MEMORY;
    if (!start || !fill || !row || !value || !column_sum) goto done;
    for (int64_t b = 0; b < rcdBlockMatrix_BlockCount(W); b++)
        for (int j = 0; j < d; j++) start[W->block_column[b] * d + j + 1] += d;
    for (int j = 0; j < n; j++) start[j + 1] += start[j];
    memcpy(fill, start, ((size_t)n + 1) * sizeof *fill);
    /* Block rows in order, so each column's rows come out sorted. */
    for (int br = 0; br < p->contact_count; br++)
        for (int64_t b = W->row_start[br]; b < W->row_start[br + 1]; b++)
            for (int i = 0; i < d; i++)
                for (int j = 0; j < d; j++) {
                    const int col = W->block_column[b] * d + j;
                    row[fill[col]] = br * d + i;
                    value[fill[col]++] = W->values[b * dd + i * d + j];
                    column_sum[col] += fabs(W->values[b * dd + i * d + j]);
                }
    double norm1 = 0.0;
    for (int j = 0; j < n; j++) norm1 = fmax(norm1, column_sum[j]);
    fprintf(f, "2\n%s\n", CSPARSE_BANNER);
    fprintf(f, "%d-by-%d, nzmax: %lld nnz: %lld, 1-norm: %g\n", n, n, (long long)nnz, (long long)nnz, norm1);
    for (int j = 0; j < n; j++) {
        fprintf(f, "    col %d : locations %lld to %lld\n", j, (long long)start[j], (long long)start[j + 1] - 1);
        for (int64_t k = start[j]; k < start[j + 1]; k++) fprintf(f, "      %d : %.17g\n", row[k], value[k]);
    }
    s = RCD_OK;
done:
    free(start);
    free(fill);
    free(row);
    free(value);
    free(column_sum);
    return s;
}

rcdStatus rcdFrictionProblem_Write(const char *path, const rcdFrictionProblem *p, rcdMatrixStorage storage,
                                   char *message, size_t capacity) {
    if (message && capacity > 0) message[0] = '\0';
    if (!path || rcdFrictionProblem_Validate(p) != RCD_OK ||
        (storage != RCD_STORAGE_DENSE && storage != RCD_STORAGE_SPARSE_BLOCK && storage != RCD_STORAGE_SPARSE)) {
        set_message(message, capacity, "%s: cannot write problem: invalid problem or storage", path ? path : "(null)");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    const int n = p->dimension * p->contact_count;
    double *dense = NULL;
    if (storage == RCD_STORAGE_DENSE) {
        if (n > MAX_DENSE_WRITE) {
            set_message(message, capacity, "%s: cannot write problem: %d rows are too many for dense storage", path,
                        n);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        dense = calloc((size_t)n * n + 1, sizeof *dense);
        if (!dense) {
            set_message(message, capacity, "%s: out of memory", path);
            return RCD_ERR_OUT_OF_MEMORY;
        }
    }
    rcdAtomicFile atomic;
    const int opened = rcdAtomicFile_Open(&atomic, path);
    if (opened != 0) {
        set_message(message, capacity, "%s: cannot write problem: %s", path, strerror(opened));
        free(dense);
        return opened == ENOMEM ? RCD_ERR_OUT_OF_MEMORY : RCD_ERR_IO;
    }
    FILE *f = atomic.stream;
    rcdStatus s = RCD_OK;
    fprintf(f, "%d\n%d\n%d\n%d\n%d\n", p->dimension, p->contact_count, (int)storage, n, n);
    if (storage == RCD_STORAGE_DENSE) write_dense(f, p, dense, n);
    else if (storage == RCD_STORAGE_SPARSE_BLOCK) write_sparse_block(f, p);
    else s = write_sparse(f, p, n);
    write_vector(f, p->q, n);
    write_vector(f, p->mu, p->contact_count);
    if (p->dimension == 3) write_vector(f, p->mu_r, p->contact_count);
    if (s != RCD_OK) {
        rcdAtomicFile_Abort(&atomic);
        set_message(message, capacity, "%s: out of memory", path);
    } else {
        const int error = rcdAtomicFile_Commit(&atomic);
        if (error != 0) {
            s = RCD_ERR_IO;
            set_message(message, capacity, "%s: cannot write problem: %s", path, strerror(error));
        }
    }
    free(dense);
    return s;
}
