/* HDF5 snapshots: exact round trip, readability by h5dump and h5py, and a
 * reader that rejects every malformed, truncated or corrupted file with one
 * line naming the file (never a crash, never a different state), and a
 * writer that leaves no file behind when it fails. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hdf5.h>

#include "check.h"
#include "io_helpers.h"
#include "rollcd/snapshot.h"

#define MESSAGE_SIZE 512

/* LeakSanitizer: HDF5 1.10 leaks one object-header struct from its free
 * lists on every metadata checksum failure (HDFGroup/hdf5#3790, fixed in
 * 1.14.5), which the corruption test provokes on purpose; H5close cannot
 * free it. The suppression covers only allocations made inside libhdf5:
 * this program's and rollcd's own allocations stay checked, and HDF5
 * handles that rollcd might leave open are caught by test_clean_shutdown. */
#if defined(__SANITIZE_ADDRESS__)
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libhdf5\n"; }
/* Without the suppression table on stderr, which test_silent_exit checks. */
const char *__lsan_default_options(void);
const char *__lsan_default_options(void) { return "print_suppressions=0"; }
#endif

/* splitmix64: a local, seeded generator (the test needs no global state). */
static uint64_t next_random(uint64_t *state) {
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *state, double lo, double hi) {
    return lo + (hi - lo) * ((double)(next_random(state) >> 11) * 0x1.0p-53);
}

/* A snapshot with valid but arbitrary content, including values that only
 * an exact binary round trip keeps: -0, a subnormal, huge magnitudes. */
static void make_snapshot(rcdSnapshot *s, int n, int m, bool displacement, uint64_t seed) {
    memset(s, 0, sizeof *s);
    CHECK_OK(rcdSnapshot_Allocate(s, n, m, displacement));
    uint64_t state = seed;
    s->meta = (rcdSnapshotMeta){
        .step = 123456789012LL,
        .time = 1234.5678901234567,
        .strain = 0.1 + 1e-17 * (double)seed,
        .box_width = 40.0 + uniform(&state, 0, 1),
        .mu_s = 0.4,
        .mu_r = 0.1,
        .wall_mu_s = INFINITY,
        .wall_mu_r = 0.05,
    };
    s->wall = (rcdWallState){
        .top_y = 30.25, .top_velocity_y = -1e-9, .top_x_displacement = 3.0 / 7.0, .top_velocity_x = 0.02,
        .bottom_y = -0.0, .bottom_force_x = -5.5, .bottom_force_y = 40.0, .top_force_x = 5.25, .top_force_y = -40.0,
    };
    for (int p = 0; p < n; p++) {
        s->x[p] = uniform(&state, 0, s->meta.box_width);
        s->y[p] = uniform(&state, 0, 30);
        s->angle[p] = uniform(&state, -100, 100);
        s->velocity_x[p] = uniform(&state, -1, 1);
        s->velocity_y[p] = uniform(&state, -1, 1);
        s->angular_velocity[p] = uniform(&state, -3, 3);
        s->radius[p] = uniform(&state, 0.3, 1.2);
        s->mass[p] = M_PI * s->radius[p] * s->radius[p];
        s->inertia[p] = 0.5 * s->mass[p] * s->radius[p] * s->radius[p];
        if (displacement) s->displacement_x[p] = uniform(&state, -10, 10);
    }
    if (n > 3) {
        s->x[0] = -0.0;
        s->velocity_x[1] = 4.9e-324;
        s->angle[2] = 1e300;
        s->angular_velocity[3] = -1e-300;
    }
    for (int c = 0; c < m && n >= 2; c++) {
        const int kind = (int)(next_random(&state) % 10);
        int i = (int)(next_random(&state) % (uint64_t)n);
        int j = (int)(next_random(&state) % (uint64_t)(n - 1));
        if (j >= i) j++;
        double nx, ny;
        if (kind == 0) {
            i = RCD_BOTTOM_WALL;
            nx = 0.0, ny = 1.0;
        } else if (kind == 1) {
            j = RCD_TOP_WALL;
            nx = 0.0, ny = 1.0;
        } else {
            const double a = uniform(&state, -M_PI, M_PI);
            nx = cos(a), ny = sin(a);
        }
        s->body_i[c] = i;
        s->body_j[c] = j;
        s->normal_x[c] = nx;
        s->normal_y[c] = ny;
        s->point_x[c] = uniform(&state, -1, s->meta.box_width + 1);
        s->point_y[c] = uniform(&state, 0, 30);
        s->gap[c] = uniform(&state, -1e-3, 1e-2);
        s->normal_force[c] = kind == 9 ? 0.0 : uniform(&state, 0, 5);
        s->tangential_force[c] = uniform(&state, -2, 2);
        s->rolling_torque[c] = uniform(&state, -0.5, 0.5);
        s->sliding[c] = (uint8_t)(next_random(&state) & 1);
        s->rolling[c] = (uint8_t)(next_random(&state) & 1);
    }
}

static bool same_array(const void *a, const void *b, size_t count, size_t size) {
    if (count == 0) return true;
    if (!a || !b) return false;
    return memcmp(a, b, count * size) == 0;
}

/* Bitwise equality of every field (so -0 differs from +0). */
static bool snapshots_equal(const rcdSnapshot *a, const rcdSnapshot *b) {
    if (memcmp(&a->meta, &b->meta, sizeof a->meta) != 0) return false;
    if (memcmp(&a->wall, &b->wall, sizeof a->wall) != 0) return false;
    if (a->disk_count != b->disk_count || a->contact_count != b->contact_count) return false;
    if ((a->displacement_x == NULL) != (b->displacement_x == NULL)) return false;
    const size_t n = (size_t)a->disk_count, m = (size_t)a->contact_count, d = sizeof(double);
    const double *da[] = {a->x, a->y, a->angle, a->velocity_x, a->velocity_y, a->angular_velocity,
                          a->radius, a->mass, a->inertia, a->displacement_x};
    const double *db[] = {b->x, b->y, b->angle, b->velocity_x, b->velocity_y, b->angular_velocity,
                          b->radius, b->mass, b->inertia, b->displacement_x};
    for (size_t k = 0; k < sizeof da / sizeof da[0]; k++)
        if ((da[k] || db[k]) && !same_array(da[k], db[k], n, d)) return false;
    const double *ca[] = {a->normal_x, a->normal_y, a->point_x, a->point_y, a->gap,
                          a->normal_force, a->tangential_force, a->rolling_torque};
    const double *cb[] = {b->normal_x, b->normal_y, b->point_x, b->point_y, b->gap,
                          b->normal_force, b->tangential_force, b->rolling_torque};
    for (size_t k = 0; k < sizeof ca / sizeof ca[0]; k++)
        if (!same_array(ca[k], cb[k], m, d)) return false;
    return same_array(a->body_i, b->body_i, m, 4) && same_array(a->body_j, b->body_j, m, 4) &&
           same_array(a->sliding, b->sliding, m, 1) && same_array(a->rolling, b->rolling, m, 1);
}

static bool is_empty(const rcdSnapshot *s) {
    rcdSnapshot zero;
    memset(&zero, 0, sizeof zero);
    return memcmp(s, &zero, sizeof zero) == 0;
}






/* ----------------------------------------------------------- round trip */

static void test_round_trip(const char *dir) {
    char path[512], message[MESSAGE_SIZE];
    join(path, sizeof path, dir, "round.h5");
    rcdSnapshot s, back;
    make_snapshot(&s, 300, 450, true, 7);
    CHECK_OK(rcdSnapshot_Validate(&s, message, sizeof message));
    CHECK_OK(rcdSnapshot_Write(path, &s, message, sizeof message));
    CHECK(message[0] == '\0');
    CHECK(no_temporaries(dir));
    CHECK_OK(rcdSnapshot_Read(path, &back, message, sizeof message));
    CHECK(snapshots_equal(&s, &back));
    CHECK(back.displacement_x != NULL);

    /* Through the engine's structs and back. */
    rcdDiskState *disks = malloc(300 * sizeof *disks);
    rcdContactData *contacts = malloc(450 * sizeof *contacts);
    CHECK_OK(rcdSnapshot_GetDisks(&back, disks));
    CHECK_OK(rcdSnapshot_GetContacts(&back, contacts));
    rcdSnapshot rebuilt;
    memset(&rebuilt, 0, sizeof rebuilt);
    CHECK_OK(rcdSnapshot_FromState(&back.meta, &back.wall, disks, 300, contacts, 450, back.displacement_x, &rebuilt));
    CHECK(snapshots_equal(&s, &rebuilt));
    free(disks);
    free(contacts);
    rcdSnapshot_Free(&rebuilt);
    rcdSnapshot_Free(&back);
    CHECK(is_empty(&back));

    /* h5dump reads every object of the file. */
    if (run_command("command -v h5dump >/dev/null 2>&1") != 0) {
        printf("notice: h5dump not found, skipping the h5dump check\n");
    } else {
        char command[1200];
        snprintf(command, sizeof command, "h5dump '%s' >/dev/null 2>&1", path);
        CHECK(run_command(command) == 0);
    }

    /* h5py, independently of the C reader. */
    const char *source = getenv("ROLLCD_SOURCE_DIR");
    if (!source) {
        printf("notice: ROLLCD_SOURCE_DIR not set, skipping the h5py check\n");
    } else {
        int wall_contact = -1;
        for (int c = 0; c < s.contact_count && wall_contact < 0; c++)
            if (s.body_i[c] == RCD_BOTTOM_WALL) wall_contact = c;
        char command[4096];
        snprintf(command, sizeof command,
                 "'%s' '%s/tests/io/check_snapshot.py' '%s' 300 450 "
                 "disks/x:0=%.17g disks/radius:17=%.17g disks/displacement_x:299=%.17g "
                 "disks/velocity_x:1=%.17g contacts/normal_force:5=%.17g contacts/body_i:%d=-1 "
                 "contacts/body_j:7=%d contacts/sliding:9=%d @time=%.17g @step=%lld @wall_mu_s=inf "
                 "@top_wall_x_displacement=%.17g",
                 check_python(), source, path, s.x[0], s.radius[17], s.displacement_x[299], s.velocity_x[1], s.normal_force[5],
                 wall_contact, s.body_j[7], s.sliding[9], s.meta.time, (long long)s.meta.step,
                 s.wall.top_x_displacement);
        const int rc = run_command(command);
        if (rc == 77) printf("notice: h5py not available, skipping the h5py check\n");
        else CHECK(rc == 0);
    }

    /* Overwriting replaces the file as a whole. */
    rcdSnapshot other;
    make_snapshot(&other, 20, 0, false, 99);
    CHECK_OK(rcdSnapshot_Write(path, &other, message, sizeof message));
    CHECK_OK(rcdSnapshot_Read(path, &back, message, sizeof message));
    CHECK(snapshots_equal(&other, &back));
    CHECK(back.displacement_x == NULL);
    CHECK(no_temporaries(dir));
    rcdSnapshot_Free(&back);
    rcdSnapshot_Free(&other);

    /* Nothing at all. */
    rcdSnapshot empty;
    memset(&empty, 0, sizeof empty);
    empty.meta.box_width = 1.0;
    CHECK_OK(rcdSnapshot_Write(path, &empty, message, sizeof message));
    CHECK_OK(rcdSnapshot_Read(path, &back, message, sizeof message));
    CHECK(snapshots_equal(&empty, &back));
    rcdSnapshot_Free(&back);
    rcdSnapshot_Free(&s);
}

/* ------------------------------------------------------------ corruption */

static unsigned char *slurp(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    const long length = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *data = malloc((size_t)length + 1);
    if (data && fread(data, 1, (size_t)length, f) != (size_t)length) {
        free(data);
        data = NULL;
    }
    fclose(f);
    *size = (size_t)length;
    return data;
}

static void spill(const char *path, const unsigned char *data, size_t size) {
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (!f) return;
    CHECK(fwrite(data, 1, size, f) == size);
    fclose(f);
}

typedef struct Outcome {
    int rejected, identical, wrong, bad_message;
} Outcome;

/* One damaged file: rejected with a proper message and an empty output, or
 * read as exactly the original. */
static void read_damaged(const char *path, const rcdSnapshot *original, Outcome *outcome, char *message) {
    rcdSnapshot back;
    const rcdStatus status = rcdSnapshot_Read(path, &back, message, MESSAGE_SIZE);
    if (status != RCD_OK) {
        outcome->rejected++;
        if (status != RCD_ERR_INVALID_ARGUMENT || !good_message(message, path) || !is_empty(&back)) {
            if (outcome->bad_message++ < 3) fprintf(stderr, "bad rejection (%d): %s\n", (int)status, message);
        }
        return;
    }
    if (snapshots_equal(original, &back) && rcdSnapshot_Validate(&back, NULL, 0) == RCD_OK) outcome->identical++;
    else outcome->wrong++;
    rcdSnapshot_Free(&back);
}

/* Points stderr at a scratch file while HDF5 is fed damaged files, to check
 * that the library printed nothing of its own. */
typedef struct Capture {
    int saved;
    char path[512];
} Capture;

static void capture_begin(Capture *c, const char *dir) {
    join(c->path, sizeof c->path, dir, "stderr.txt");
    fflush(stderr);
    c->saved = dup(2);
    int fd = open(c->path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) {
        dup2(fd, 2);
        close(fd);
    }
}

static long capture_end(Capture *c) {
    fflush(stderr);
    dup2(c->saved, 2);
    close(c->saved);
    struct stat st;
    const long size = stat(c->path, &st) == 0 ? (long)st.st_size : -1;
    remove(c->path);
    return size;
}

/* HDF5 1.10 cannot shut down cleanly after a metadata checksum failure and
 * says so on stderr at exit when its error printing is on: a process that
 * read such a file must still exit with nothing printed. */
static void test_silent_exit(const char *dir, const char *bad_path) {
    char captured[512];
    join(captured, sizeof captured, dir, "child_stderr.txt");
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = open(captured, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (fd >= 0) dup2(fd, 2), close(fd);
        char message[MESSAGE_SIZE];
        rcdSnapshot back;
        exit(rcdSnapshot_Read(bad_path, &back, message, sizeof message) == RCD_OK ? 3 : 0);
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    struct stat st;
    CHECK(stat(captured, &st) == 0 && st.st_size == 0);
    if (stat(captured, &st) == 0 && st.st_size > 0) {
        char command[700];
        snprintf(command, sizeof command, "head -c 400 '%s' >&2", captured);
        (void)run_command(command);
    }
}

static void test_corruption(const char *dir) {
    char good[512], bad[512], message[MESSAGE_SIZE];
    join(good, sizeof good, dir, "good.h5");
    join(bad, sizeof bad, dir, "bad.h5");
    rcdSnapshot s;
    make_snapshot(&s, 250, 400, true, 11);
    CHECK_OK(rcdSnapshot_Write(good, &s, message, sizeof message));
    size_t size = 0;
    unsigned char *data = slurp(good, &size);
    CHECK(data != NULL && size > 1000);
    if (!data) return;

    Capture capture;
    capture_begin(&capture, dir);
    Outcome cut = {0};
    /* Cut points: the superblock's first bytes, then spread over the file. */
    const size_t early[] = {0, 1, 4, 8, 9, 16, 40, 47, 48, 100, 200, 511, 512};
    size_t cuts = 0;
    for (size_t k = 0; k < sizeof early / sizeof early[0]; k++, cuts++) {
        spill(bad, data, early[k] < size ? early[k] : size - 1);
        read_damaged(bad, &s, &cut, message);
    }
    for (int k = 1; k <= 30; k++, cuts++) {
        spill(bad, data, size * (size_t)k / 31);
        read_damaged(bad, &s, &cut, message);
    }
    spill(bad, data, size - 1);
    read_damaged(bad, &s, &cut, message);
    cuts++;

    Outcome flip = {0};
    char checksum_failure[512] = "";
    uint64_t state = 2024;
    unsigned char *copy = malloc(size);
    const int flips = 400;
    for (int k = 0; k < flips && copy; k++) {
        memcpy(copy, data, size);
        /* A quarter of the flips hit the first 4 KiB, where the superblock
         * and most object headers are; the rest land anywhere. */
        const size_t span = (k % 4 == 0 && size > 4096) ? 4096 : size;
        const size_t offset = (size_t)(next_random(&state) % span);
        copy[offset] ^= (unsigned char)(1 + next_random(&state) % 255);
        spill(bad, copy, size);
        read_damaged(bad, &s, &flip, message);
        if (!checksum_failure[0] && strstr(message, "metadata checksum")) {
            join(checksum_failure, sizeof checksum_failure, dir, "checksum.h5");
            spill(checksum_failure, copy, size);
        }
    }
    free(copy);
    const long printed = capture_end(&capture);

    printf("truncation: %zu cuts, %d rejected, %d identical; flips: %d, %d rejected, %d identical\n", cuts,
           cut.rejected, cut.identical, flips, flip.rejected, flip.identical);
    CHECK(cut.rejected == (int)cuts); /* every cut loses checksummed data */
    CHECK(cut.wrong == 0 && cut.bad_message == 0);
    CHECK(flip.wrong == 0 && flip.bad_message == 0);
    CHECK(flip.rejected + flip.identical == flips);
    CHECK(flip.rejected > flips / 2);
    CHECK(printed == 0); /* HDF5 printed nothing: the message is the only report */
    CHECK(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0); /* every damaged file was closed */
    CHECK(checksum_failure[0] != '\0');
    if (checksum_failure[0]) test_silent_exit(dir, checksum_failure);
    free(data);
    rcdSnapshot_Free(&s);
}

/* ------------------------------------------------------ not a snapshot */

static void test_bad_files(const char *dir) {
    char path[512], message[MESSAGE_SIZE];
    rcdSnapshot back;


    join(path, sizeof path, dir, "missing.h5");
    CHECK(rcdSnapshot_Read(path, &back, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path));
    CHECK(strstr(message, "No such file") != NULL);
    CHECK(is_empty(&back));
    printf("missing file: %s\n", message);

    join(path, sizeof path, dir, "text.h5");
    FILE *f = fopen(path, "w");
    if (f) {
        fputs("step,time\n1,0.5\n", f);
        fclose(f);
    }
    CHECK(rcdSnapshot_Read(path, &back, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path));
    CHECK(strstr(message, "not an HDF5 file") != NULL);
    printf("text file: %s\n", message);

    CHECK(rcdSnapshot_Read(dir, &back, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, dir));

    /* An HDF5 file of some other program. */
    join(path, sizeof path, dir, "foreign.h5");
    hid_t file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(file >= 0);
    if (file >= 0) H5Fclose(file);
    CHECK(rcdSnapshot_Read(path, &back, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path));
    CHECK(strstr(message, "format") != NULL);
    printf("foreign HDF5 file: %s\n", message);

    /* A small message buffer is truncated, never overrun. */
    char tiny[8];
    memset(tiny, 'x', sizeof tiny);
    CHECK(rcdSnapshot_Read(path, &back, tiny, sizeof tiny) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(memchr(tiny, '\0', sizeof tiny) != NULL);
    CHECK(rcdSnapshot_Read(path, &back, NULL, 0) == RCD_ERR_INVALID_ARGUMENT);

    /* The reader leaves HDF5's automatic printing off (see snapshot.h). */
    H5E_auto2_t function = NULL;
    void *function_data = NULL;
    H5Eget_auto2(H5E_DEFAULT, &function, &function_data);
    CHECK(function == NULL);
}

/* ----------------------------------------------------- crafted contents */

typedef void (*Mutation)(hid_t file, const rcdSnapshot *s);

static void write_f64(hid_t file, const char *name, hsize_t index, double value) {
    hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    hid_t space = H5Dget_space(d);
    hid_t one = H5Screate_simple(1, (hsize_t[]){1}, NULL);
    H5Sselect_elements(space, H5S_SELECT_SET, 1, &index);
    CHECK(H5Dwrite(d, H5T_NATIVE_DOUBLE, one, space, H5P_DEFAULT, &value) >= 0);
    H5Sclose(one), H5Sclose(space), H5Dclose(d);
}

static void write_i32(hid_t file, const char *name, hsize_t index, int32_t value, hid_t memory_type) {
    hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    hid_t space = H5Dget_space(d);
    hid_t one = H5Screate_simple(1, (hsize_t[]){1}, NULL);
    H5Sselect_elements(space, H5S_SELECT_SET, 1, &index);
    uint8_t byte = (uint8_t)value;
    CHECK(H5Dwrite(d, memory_type, one, space, H5P_DEFAULT, memory_type == H5T_NATIVE_UINT8 ? (void *)&byte : (void *)&value) >= 0);
    H5Sclose(one), H5Sclose(space), H5Dclose(d);
}

/* Replaces dataset name by one of the given type and shape, zero-filled. */
static void replace_dataset(hid_t file, const char *name, hid_t type, int rank, const hsize_t *dims) {
    CHECK(H5Ldelete(file, name, H5P_DEFAULT) >= 0);
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t d = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(d >= 0);
    hsize_t total = 1;
    for (int k = 0; k < rank; k++) total *= dims[k];
    void *zeros = calloc((size_t)total + 1, 8);
    CHECK(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros) >= 0);
    free(zeros);
    H5Dclose(d), H5Sclose(space);
}

static void replace_attribute(hid_t file, const char *name, hid_t type, const void *value) {
    if (H5Aexists(file, name) > 0) CHECK(H5Adelete(file, name) >= 0);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    CHECK(a >= 0 && H5Awrite(a, type, value) >= 0);
    H5Aclose(a), H5Sclose(space);
}

static void m_no_radius(hid_t f, const rcdSnapshot *s) {
    (void)s;
    CHECK(H5Ldelete(f, "/disks/radius", H5P_DEFAULT) >= 0);
}
static void m_no_contacts(hid_t f, const rcdSnapshot *s) {
    (void)s;
    CHECK(H5Ldelete(f, "/contacts", H5P_DEFAULT) >= 0);
}
static void m_rank2(hid_t f, const rcdSnapshot *s) {
    replace_dataset(f, "/disks/mass", H5T_IEEE_F64LE, 2, (hsize_t[]){(hsize_t)s->disk_count, 1});
}
static void m_short(hid_t f, const rcdSnapshot *s) {
    replace_dataset(f, "/disks/y", H5T_IEEE_F64LE, 1, (hsize_t[]){(hsize_t)s->disk_count - 1});
}
static void m_float32(hid_t f, const rcdSnapshot *s) {
    replace_dataset(f, "/contacts/gap", H5T_IEEE_F32LE, 1, (hsize_t[]){(hsize_t)s->contact_count});
}
static void m_int64(hid_t f, const rcdSnapshot *s) {
    replace_dataset(f, "/contacts/body_i", H5T_STD_I64LE, 1, (hsize_t[]){(hsize_t)s->contact_count});
}
static void m_displacement_long(hid_t f, const rcdSnapshot *s) {
    replace_dataset(f, "/disks/displacement_x", H5T_IEEE_F64LE, 1, (hsize_t[]){(hsize_t)s->disk_count + 1});
}
static void m_body_j_range(hid_t f, const rcdSnapshot *s) {
    int c = 0;
    while (s->body_j[c] == RCD_TOP_WALL) c++;
    write_i32(f, "/contacts/body_j", (hsize_t)c, s->disk_count, H5T_NATIVE_INT32);
}
static void m_body_i_top(hid_t f, const rcdSnapshot *s) { (void)s, write_i32(f, "/contacts/body_i", 0, RCD_TOP_WALL, H5T_NATIVE_INT32); }
static void m_self_contact(hid_t f, const rcdSnapshot *s) {
    int c = 0;
    while (s->body_i[c] < 0 || s->body_j[c] < 0) c++;
    write_i32(f, "/contacts/body_j", (hsize_t)c, s->body_i[c], H5T_NATIVE_INT32);
}
static void m_nan_x(hid_t f, const rcdSnapshot *s) { (void)s, write_f64(f, "/disks/x", 5, NAN); }
static void m_inf_force(hid_t f, const rcdSnapshot *s) { (void)s, write_f64(f, "/contacts/normal_force", 3, INFINITY); }
static void m_zero_radius(hid_t f, const rcdSnapshot *s) { (void)s, write_f64(f, "/disks/radius", 4, 0.0); }
static void m_long_normal(hid_t f, const rcdSnapshot *s) { (void)s, write_f64(f, "/contacts/normal_x", 2, 2.0); }
static void m_flag(hid_t f, const rcdSnapshot *s) { (void)s, write_i32(f, "/contacts/sliding", 1, 7, H5T_NATIVE_UINT8); }
static void m_format(hid_t f, const rcdSnapshot *s) {
    (void)s;
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 6);
    replace_attribute(f, "format", type, "other");
    H5Tclose(type);
}
static void m_version(hid_t f, const rcdSnapshot *s) {
    (void)s;
    const int32_t v = 2;
    replace_attribute(f, "version", H5T_NATIVE_INT32, &v);
}
static void m_soft_link(hid_t f, const rcdSnapshot *s) {
    (void)s;
    CHECK(H5Ldelete(f, "/disks/angle", H5P_DEFAULT) >= 0);
    CHECK(H5Lcreate_soft("/disks/x", f, "/disks/angle", H5P_DEFAULT, H5P_DEFAULT) >= 0);
}
static void m_external_group(hid_t f, const rcdSnapshot *s) {
    (void)s;
    CHECK(H5Ldelete(f, "/contacts", H5P_DEFAULT) >= 0);
    CHECK(H5Lcreate_external("elsewhere.h5", "/contacts", f, "/contacts", H5P_DEFAULT, H5P_DEFAULT) >= 0);
}
static void m_no_time(hid_t f, const rcdSnapshot *s) {
    (void)s;
    CHECK(H5Adelete(f, "time") >= 0);
}
static void m_time_int(hid_t f, const rcdSnapshot *s) {
    (void)s;
    const int32_t v = 3;
    replace_attribute(f, "time", H5T_NATIVE_INT32, &v);
}
static void m_time_inf(hid_t f, const rcdSnapshot *s) {
    (void)s;
    const double v = INFINITY;
    replace_attribute(f, "time", H5T_NATIVE_DOUBLE, &v);
}
static void m_disk_count(hid_t f, const rcdSnapshot *s) {
    const int64_t v = s->disk_count + 1;
    replace_attribute(f, "disk_count", H5T_NATIVE_INT64, &v);
}
static void m_negative_count(hid_t f, const rcdSnapshot *s) {
    (void)s;
    const int64_t v = -1;
    replace_attribute(f, "contact_count", H5T_NATIVE_INT64, &v);
}
static void m_mu_nan(hid_t f, const rcdSnapshot *s) {
    (void)s;
    const double v = NAN;
    replace_attribute(f, "mu_r", H5T_NATIVE_DOUBLE, &v);
}

typedef struct Case {
    const char *name;
    Mutation mutate;
    const char *expect; /* a word the message must hold */
} Case;

static void test_crafted(const char *dir) {
    const Case cases[] = {
        {"missing dataset", m_no_radius, "/disks/radius"},
        {"missing group", m_no_contacts, "/contacts"},
        {"rank 2", m_rank2, "one-dimensional"},
        {"short dataset", m_short, "/disks/y"},
        {"float32", m_float32, "float64"},
        {"int64 indices", m_int64, "int32"},
        {"long optional dataset", m_displacement_long, "displacement_x"},
        {"body_j out of range", m_body_j_range, "body_j"},
        {"top wall as body_i", m_body_i_top, "body_i"},
        {"self contact", m_self_contact, "itself"},
        {"NaN position", m_nan_x, "not finite"},
        {"infinite force", m_inf_force, "normal_force"},
        {"zero radius", m_zero_radius, "positive"},
        {"normal not unit", m_long_normal, "unit"},
        {"flag not 0/1", m_flag, "flags"},
        {"soft link", m_soft_link, "/disks/angle"},
        {"external link", m_external_group, "external"},
        {"wrong format", m_format, "format"},
        {"wrong version", m_version, "version"},
        {"missing attribute", m_no_time, "'time'"},
        {"attribute type", m_time_int, "float64"},
        {"infinite time", m_time_inf, "time"},
        {"inconsistent count", m_disk_count, "elements"},
        {"negative count", m_negative_count, "out of range"},
        {"NaN coefficient", m_mu_nan, "mu_r"},
    };
    char path[512], message[MESSAGE_SIZE];
    join(path, sizeof path, dir, "crafted.h5");
    rcdSnapshot s;
    make_snapshot(&s, 40, 60, true, 5);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        CHECK_OK(rcdSnapshot_Write(path, &s, message, sizeof message));
        hid_t file = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
        CHECK(file >= 0);
        if (file < 0) continue;
        cases[k].mutate(file, &s);
        CHECK(H5Fclose(file) >= 0);
        rcdSnapshot back;
        const rcdStatus status = rcdSnapshot_Read(path, &back, message, sizeof message);
        const bool ok = status == RCD_ERR_INVALID_ARGUMENT && good_message(message, path) &&
                        strstr(message, cases[k].expect) != NULL && is_empty(&back);
        CHECK(ok);
        if (!ok) fprintf(stderr, "case '%s': status %d, message: %s\n", cases[k].name, (int)status, message);
        if (status == RCD_OK) rcdSnapshot_Free(&back);
    }
    printf("crafted: %zu cases, e.g. %s\n", sizeof cases / sizeof cases[0], message);
    rcdSnapshot_Free(&s);
}

/* --------------------------------------------------------- failed writes */

static void test_failed_writes(const char *dir) {
    char path[512], sub[512], message[MESSAGE_SIZE];
    rcdSnapshot s;
    make_snapshot(&s, 30, 40, false, 3);

    /* A folder that does not exist. */
    join(path, sizeof path, dir, "nowhere/snap.h5");
    CHECK(rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_ERR_IO);
    CHECK(good_message(message, path));
    CHECK(!file_exists(path));
    printf("missing folder: %s\n", message);

    /* A parent that is a file. */
    join(sub, sizeof sub, dir, "plain.txt");
    FILE *f = fopen(sub, "w");
    if (f) fclose(f);
    join(path, sizeof path, sub, "snap.h5");
    CHECK(rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_ERR_IO);
    CHECK(good_message(message, path));

    /* A read-only folder; root ignores the mode bits, so probe first. */
    join(sub, sizeof sub, dir, "readonly");
    CHECK(mkdir(sub, 0755) == 0);
    CHECK(chmod(sub, 0555) == 0);
    char probe[600];
    join(probe, sizeof probe, sub, "probe");
    int fd = open(probe, O_WRONLY | O_CREAT, 0644);
    if (fd >= 0) {
        close(fd);
        remove(probe);
        printf("notice: running with privileges that ignore folder permissions, skipping the read-only case\n");
    } else {
        join(path, sizeof path, sub, "snap.h5");
        CHECK(rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_ERR_IO);
        CHECK(good_message(message, path));
        CHECK(!file_exists(path));
        CHECK(no_temporaries(sub));
        printf("read-only folder: %s\n", message);
    }
    chmod(sub, 0755);

    /* The target is a folder: the rename fails after the data is written,
     * and the temporary must go. */
    join(path, sizeof path, dir, "target_folder");
    CHECK(mkdir(path, 0755) == 0);
    CHECK(rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_ERR_IO);
    CHECK(good_message(message, path));
    struct stat st;
    CHECK(stat(path, &st) == 0 && S_ISDIR(st.st_mode));
    CHECK(no_temporaries(dir));
    printf("target is a folder: %s\n", message);

    /* An invalid snapshot is refused before any file is made. */
    join(path, sizeof path, dir, "invalid.h5");
    s.radius[3] = NAN;
    CHECK(rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path) && strstr(message, "radius") != NULL);
    CHECK(!file_exists(path));
    CHECK(no_temporaries(dir));
    s.radius[3] = 1.0;
    s.body_j[0] = 30;
    CHECK(rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(!file_exists(path));
    CHECK(rcdSnapshot_Write(NULL, &s, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdSnapshot_Write(path, NULL, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    rcdSnapshot_Free(&s);
}

/* Every HDF5 handle the reader and writer open is closed again, on success
 * and on validation failures: no file or object stays open, and in a
 * process that met no checksum failure (see above) H5close shuts HDF5 down
 * completely, with nothing printed even though automatic printing is on. */
static void test_clean_shutdown(const char *dir, H5E_auto2_t printer, void *printer_data) {
    char captured[512], path[512], message[MESSAGE_SIZE];
    join(captured, sizeof captured, dir, "shutdown_stderr.txt");
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = open(captured, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (fd >= 0) dup2(fd, 2), close(fd);
        rcdSnapshot s, back;
        make_snapshot(&s, 30, 40, true, 8);
        join(path, sizeof path, dir, "shutdown.h5");
        int failures = 0;
        failures += rcdSnapshot_Write(path, &s, message, sizeof message) != RCD_OK;
        failures += rcdSnapshot_Read(path, &back, message, sizeof message) != RCD_OK;
        rcdSnapshot_Free(&back);
        /* Validation failures at each stage of the reader. */
        failures += rcdSnapshot_Read(dir, &back, message, sizeof message) == RCD_OK;
        join(path, sizeof path, dir, "shutdown_foreign.h5");
        hid_t file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        const int32_t version = 1;
        hid_t space = H5Screate(H5S_SCALAR);
        hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, H5T_VARIABLE);
        const char *format = "rollcd-snapshot";
        hid_t a = H5Acreate2(file, "format", type, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, type, &format), H5Aclose(a);
        a = H5Acreate2(file, "version", H5T_NATIVE_INT32, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_INT32, &version), H5Aclose(a);
        H5Tclose(type), H5Sclose(space), H5Fclose(file);
        failures += rcdSnapshot_Read(path, &back, message, sizeof message) == RCD_OK;
        failures += strstr(message, "missing attribute 'step'") == NULL; /* variable-length format accepted */
        s.disk_count--; /* contact indices now out of range: refused by the writer */
        failures += rcdSnapshot_Write(path, &s, message, sizeof message) == RCD_OK;
        s.disk_count++;
        rcdSnapshot_Free(&s);
        failures += H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0;
        H5Eset_auto2(H5E_DEFAULT, printer, printer_data);
        H5close();
        exit(failures == 0 ? 0 : 3);
    }
    int status = 0;
    CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    struct stat st;
    CHECK(stat(captured, &st) == 0 && st.st_size == 0);
}

int main(void) {
    /* HDF5's default printer, before rollcd turns printing off. */
    H5E_auto2_t printer = NULL;
    void *printer_data = NULL;
    H5Eget_auto2(H5E_DEFAULT, &printer, &printer_data);
    const char *base = getenv("TMPDIR");
    char dir[512];
    snprintf(dir, sizeof dir, "%s/rollcd_io_snapshot_XXXXXX", base && base[0] ? base : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    test_clean_shutdown(dir, printer, printer_data);
    test_round_trip(dir);
    test_corruption(dir);
    test_bad_files(dir);
    test_crafted(dir);
    test_failed_writes(dir);
    CHECK(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) == 0);

    char command[600];
    snprintf(command, sizeof command, "rm -rf '%s'", dir);
    if (run_command(command) != 0) fprintf(stderr, "could not remove %s\n", dir);
    /* Releases HDF5's library state now rather than in its atexit handler,
     * so leak checkers see only what the program itself still holds. */
    H5close();
    return check_report("test_io_snapshot");
}
