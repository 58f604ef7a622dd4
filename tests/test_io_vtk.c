/* VTK XML output: particles, contact lines (short across x = L) and a .pvd
 * collection, read back by VTK's own reader (python3-vtk9), plus the
 * argument checks and atomic-write guarantees. */
#include <dirent.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "io_helpers.h"
#include "rollcd/vtk.h"

#define MESSAGE_SIZE 512
#define ROWS 6
#define COLS 20
#define RADIUS 0.5

/* A square lattice of touching disks in a box of width COLS * 2R, so that
 * the last disk of each row touches the first through x = L. */
typedef struct Lattice {
    rcdDiskState disks[ROWS * COLS];
    bool load_carrying[ROWS * COLS];
    double displacement_x[ROWS * COLS];
    rcdContactData contacts[3 * ROWS * COLS];
    int disk_count, contact_count;
    double box_width;
} Lattice;

static void make_lattice(Lattice *lat) {
    memset(lat, 0, sizeof *lat);
    lat->box_width = COLS * 2.0 * RADIUS;
    for (int r = 0; r < ROWS; r++) {
        for (int c = 0; c < COLS; c++) {
            const int p = r * COLS + c;
            lat->disks[p] = (rcdDiskState){
                .x = RADIUS + 2.0 * RADIUS * c,
                .y = RADIUS + 2.0 * RADIUS * r,
                .angle = 0.01 * p,
                .velocity_x = 0.1 * r,
                .velocity_y = -0.001 * c,
                .angular_velocity = 0.5 - 0.01 * p,
                .radius = RADIUS,
                .mass = M_PI * RADIUS * RADIUS,
                .inertia = 0.5 * M_PI * pow(RADIUS, 4),
            };
            lat->load_carrying[p] = (p % 3) != 0;
            lat->displacement_x[p] = 1.0 / 3.0 * r - 0.25 * c;
        }
    }
    lat->disk_count = ROWS * COLS;
    int k = 0;
    for (int r = 0; r < ROWS; r++) {
        for (int c = 0; c < COLS; c++) {
            const int p = r * COLS + c;
            const int right = r * COLS + (c + 1) % COLS; /* wraps at c = COLS - 1 */
            const int q = p + 1; /* varies the forces and flags over the contacts */
            lat->contacts[k++] = (rcdContactData){
                .body_i = p, .body_j = right, .normal_x = 1.0, .normal_y = 0.0,
                .point_x = lat->disks[p].x + RADIUS, .point_y = lat->disks[p].y,
                .normal_force = (double)(q % 5), .tangential_force = 0.1 * (q % 7) - 0.3,
                .rolling_torque = 0.01 * (q % 3), .sliding = (q % 2) == 0, .rolling = (q % 3) == 0,
            };
            if (r + 1 < ROWS) {
                lat->contacts[k++] = (rcdContactData){
                    .body_i = p, .body_j = p + COLS, .normal_x = 0.0, .normal_y = 1.0,
                    .point_x = lat->disks[p].x, .point_y = lat->disks[p].y + RADIUS,
                    .normal_force = 1.5, .tangential_force = -0.2, .rolling_torque = 0.0,
                    .sliding = false, .rolling = true,
                };
            }
            if (r == 0) {
                lat->contacts[k++] = (rcdContactData){
                    .body_i = RCD_BOTTOM_WALL, .body_j = p, .normal_x = 0.0, .normal_y = 1.0,
                    .point_x = lat->disks[p].x, .point_y = 0.0, .normal_force = 2.0,
                };
            }
            if (r == ROWS - 1) {
                lat->contacts[k++] = (rcdContactData){
                    .body_i = p, .body_j = RCD_TOP_WALL, .normal_x = 0.0, .normal_y = 1.0,
                    /* The engine's point may be an image beyond [0, L). */
                    .point_x = lat->disks[p].x + lat->box_width, .point_y = lat->disks[p].y + RADIUS,
                    .normal_force = 2.0, .sliding = true,
                };
            }
        }
    }
    lat->contact_count = k;
}






/* The jobs for tests/io/check_vtk.py, run in one Python process at the end
 * (VTK's import dominates the cost of each). */
typedef struct Batch {
    char text[65536];
    int jobs;
} Batch;

static void python_check(Batch *batch, const char *args) {
    const size_t used = strlen(batch->text);
    const int n = snprintf(batch->text + used, sizeof batch->text - used, "%s%s", batch->jobs ? " -- " : "", args);
    CHECK(n > 0 && (size_t)n < sizeof batch->text - used);
    batch->jobs++;
}

/* A missing VTK (exit status 77) is a notice, not a failure. */
static void run_python_checks(const Batch *batch) {
    const char *source = getenv("ROLLCD_SOURCE_DIR");
    if (!source) {
        printf("notice: ROLLCD_SOURCE_DIR not set, skipping the VTK reader checks\n");
        return;
    }
    const size_t size = strlen(batch->text) + strlen(source) + strlen(check_python()) + 128;
    char *command = malloc(size);
    snprintf(command, size, "'%s' '%s/tests/io/check_vtk.py' %s", check_python(), source, batch->text);
    const int rc = run_command(command);
    if (rc == 77) printf("notice: VTK's Python bindings not available, skipping the VTK reader checks\n");
    else CHECK(rc == 0);
    if (rc == 0) printf("VTK reader: %d files checked\n", batch->jobs);
    free(command);
}

/* Appends one "key=value" expectation with an exact %.17g value. */
static void expect(char *args, size_t size, const char *key, double value) {
    const size_t used = strlen(args);
    snprintf(args + used, size - used, " %s=%.17g", key, value);
}

static void test_particles(const char *dir, const Lattice *lat, Batch *batch) {
    char path[512], message[MESSAGE_SIZE], args[4096], key[64];
    join(path, sizeof path, dir, "particles_0000.vtp");
    CHECK_OK(rcdVtk_WriteParticles(path, lat->disks, lat->disk_count, lat->load_carrying, lat->displacement_x,
                                   message, sizeof message));
    CHECK(message[0] == '\0');
    snprintf(args, sizeof args, "particles '%s' %d radius,velocity,angle,angular_velocity,load_carrying,displacement_x",
             path, lat->disk_count);
    const int p = 37;
    snprintf(key, sizeof key, "X:%d:0", p), expect(args, sizeof args, key, lat->disks[p].x);
    snprintf(key, sizeof key, "X:%d:1", p), expect(args, sizeof args, key, lat->disks[p].y);
    snprintf(key, sizeof key, "X:%d:2", p), expect(args, sizeof args, key, 0.0);
    snprintf(key, sizeof key, "P:radius:%d:0", p), expect(args, sizeof args, key, lat->disks[p].radius);
    snprintf(key, sizeof key, "P:velocity:%d:0", p), expect(args, sizeof args, key, lat->disks[p].velocity_x);
    snprintf(key, sizeof key, "P:velocity:%d:1", p), expect(args, sizeof args, key, lat->disks[p].velocity_y);
    snprintf(key, sizeof key, "P:velocity:%d:2", p), expect(args, sizeof args, key, 0.0);
    snprintf(key, sizeof key, "P:angle:%d:0", p), expect(args, sizeof args, key, lat->disks[p].angle);
    snprintf(key, sizeof key, "P:angular_velocity:%d:0", p),
        expect(args, sizeof args, key, lat->disks[p].angular_velocity);
    snprintf(key, sizeof key, "P:load_carrying:%d:0", p), expect(args, sizeof args, key, lat->load_carrying[p]);
    snprintf(key, sizeof key, "P:load_carrying:%d:0", 3), expect(args, sizeof args, key, lat->load_carrying[3]);
    snprintf(key, sizeof key, "P:displacement_x:%d:0", p),
        expect(args, sizeof args, key, lat->displacement_x[p]);
    python_check(batch, args);

    /* Without the optional arrays, a later time. */
    join(path, sizeof path, dir, "particles_0001.vtp");
    CHECK_OK(rcdVtk_WriteParticles(path, lat->disks, lat->disk_count, NULL, NULL, message, sizeof message));
    snprintf(args, sizeof args, "particles '%s' %d radius,velocity,angle,angular_velocity", path, lat->disk_count);
    python_check(batch, args);

    /* No disks at all is still a valid file. */
    join(path, sizeof path, dir, "particles_empty.vtp");
    CHECK_OK(rcdVtk_WriteParticles(path, NULL, 0, NULL, NULL, message, sizeof message));
    snprintf(args, sizeof args, "particles '%s' 0 radius,velocity,angle,angular_velocity", path);
    python_check(batch, args);
}

/* The index of the first contact from disk p to the disk on its right. */
static int right_contact(const Lattice *lat, int p) {
    for (int k = 0; k < lat->contact_count; k++)
        if (lat->contacts[k].body_i == p && lat->contacts[k].normal_x == 1.0) return k;
    return -1;
}

static void test_contacts(const char *dir, const Lattice *lat, Batch *batch) {
    char path[512], message[MESSAGE_SIZE], args[4096], key[64];
    const char *names = "normal_force,tangential_force,rolling_torque,class,body_i,body_j";
    /* Touching disks and wall contacts: no line longer than a diameter
     * (plus round-off), which fails if a wrap line spans the box. */
    const double max_length = 2.0 * RADIUS + 1e-9;

    join(path, sizeof path, dir, "contacts_0000.vtp");
    CHECK_OK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, lat->contacts, lat->contact_count,
                                  lat->box_width, NULL, message, sizeof message));
    snprintf(args, sizeof args, "contacts '%s' %d %.17g %s", path, lat->contact_count, max_length, names);
    /* The wrap contact of row 2: from the last disk to the first one's image. */
    const int last = 2 * COLS + COLS - 1;
    const int k = right_contact(lat, last);
    CHECK(k >= 0 && lat->contacts[k].body_j == 2 * COLS);
    snprintf(key, sizeof key, "X:%d:0", 2 * k), expect(args, sizeof args, key, lat->disks[last].x);
    snprintf(key, sizeof key, "X:%d:0", 2 * k + 1), expect(args, sizeof args, key, lat->disks[last].x + 2 * RADIUS);
    snprintf(key, sizeof key, "X:%d:1", 2 * k + 1), expect(args, sizeof args, key, lat->disks[2 * COLS].y);
    snprintf(key, sizeof key, "C:normal_force:%d:0", k), expect(args, sizeof args, key, lat->contacts[k].normal_force);
    snprintf(key, sizeof key, "C:tangential_force:%d:0", k),
        expect(args, sizeof args, key, lat->contacts[k].tangential_force);
    snprintf(key, sizeof key, "C:rolling_torque:%d:0", k),
        expect(args, sizeof args, key, lat->contacts[k].rolling_torque);
    snprintf(key, sizeof key, "C:body_i:%d:0", k), expect(args, sizeof args, key, last);
    /* Classes from the engine's flags: one of each kind. */
    int seen[5] = {0};
    for (int c = 0; c < lat->contact_count; c++) {
        const rcdContactData *ct = &lat->contacts[c];
        const int cls = !(ct->normal_force > 0) ? -1 : ct->sliding ? (ct->rolling ? 2 : 0) : (ct->rolling ? 1 : 3);
        if (seen[cls + 1]++ == 0) {
            snprintf(key, sizeof key, "C:class:%d:0", c);
            expect(args, sizeof args, key, cls);
        }
    }
    for (int c = 0; c < 5; c++) CHECK(seen[c] > 0);
    /* A top-wall contact whose point was given as an image beyond L. */
    for (int c = 0; c < lat->contact_count; c++) {
        if (lat->contacts[c].body_j != RCD_TOP_WALL) continue;
        const rcdDiskState *d = &lat->disks[lat->contacts[c].body_i];
        snprintf(key, sizeof key, "X:%d:0", 2 * c + 1), expect(args, sizeof args, key, d->x);
        snprintf(key, sizeof key, "X:%d:1", 2 * c + 1), expect(args, sizeof args, key, d->y + RADIUS);
        break;
    }
    python_check(batch, args);

    /* Classes from the caller, with analysis.h's NO_FORCE (4) mapped to -1. */
    int *classes = malloc((size_t)lat->contact_count * sizeof *classes);
    for (int c = 0; c < lat->contact_count; c++) classes[c] = c % 5;
    join(path, sizeof path, dir, "contacts_0001.vtp");
    CHECK_OK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, lat->contacts, lat->contact_count,
                                  lat->box_width, classes, message, sizeof message));
    snprintf(args, sizeof args, "contacts '%s' %d %.17g %s", path, lat->contact_count, max_length, names);
    expect(args, sizeof args, "C:class:3:0", 3);
    expect(args, sizeof args, "C:class:4:0", -1);
    expect(args, sizeof args, "C:class:6:0", 1);
    python_check(batch, args);

    /* Bad classes, bodies, values and boxes are refused, leaving no file. */
    join(path, sizeof path, dir, "contacts_bad.vtp");
    classes[2] = 5;
    CHECK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, lat->contacts, lat->contact_count, lat->box_width,
                               classes, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path) && strstr(message, "class") != NULL);
    free(classes);
    rcdContactData bad[2] = {lat->contacts[0], lat->contacts[1]};
    bad[1].body_j = lat->disk_count;
    CHECK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, bad, 2, lat->box_width, NULL, message,
                               sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path) && strstr(message, "contact 1") != NULL);
    bad[1] = lat->contacts[1];
    bad[0].body_i = RCD_TOP_WALL;
    CHECK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, bad, 2, lat->box_width, NULL, message,
                               sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    bad[0] = lat->contacts[0];
    bad[0].normal_force = NAN;
    CHECK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, bad, 2, lat->box_width, NULL, message,
                               sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    bad[0] = lat->contacts[0];
    CHECK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, bad, 2, 0.0, NULL, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdVtk_WriteContacts(path, NULL, 0, bad, 2, lat->box_width, NULL, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(!file_exists(path));

    /* No contacts is a valid, empty file. */
    join(path, sizeof path, dir, "contacts_empty.vtp");
    CHECK_OK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, NULL, 0, lat->box_width, NULL, message,
                                  sizeof message));
    snprintf(args, sizeof args, "contacts '%s' 0 0 %s", path, names);
    python_check(batch, args);
}

static int count_in_file(const char *path, const char *needle) {
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char text[8192];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    int count = 0;
    for (const char *p = text; (p = strstr(p, needle)) != NULL; p += strlen(needle)) count++;
    return count;
}

static void test_pvd(const char *dir, const Lattice *lat, Batch *batch) {
    char path[512], odd[512], message[MESSAGE_SIZE], args[2048];
    /* A file name that needs XML escaping must still resolve. */
    join(odd, sizeof odd, dir, "particles_a&b'<2>.vtp");
    CHECK_OK(rcdVtk_WriteParticles(odd, lat->disks, lat->disk_count, NULL, NULL, message, sizeof message));
    const rcdPvdEntry entries[] = {
        {0.0, "particles_0000.vtp"},
        {0.5, "particles_0001.vtp"},
        {1.25, "particles_a&b'<2>.vtp"},
    };
    join(path, sizeof path, dir, "particles.pvd");
    CHECK_OK(rcdPvd_Write(path, entries, 3, message, sizeof message));
    FILE *f = fopen(path, "r");
    char text[4096] = "";
    if (f) {
        const size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = '\0';
        fclose(f);
    }
    CHECK(strstr(text, "a&amp;b&apos;&lt;2&gt;.vtp") != NULL);
    snprintf(args, sizeof args, "pvd '%s' 0 0.5 1.25", path);
    python_check(batch, args);

    const rcdPvdEntry contact_entries[] = {{0.0, "contacts_0000.vtp"}, {0.5, "contacts_0001.vtp"}};
    join(path, sizeof path, dir, "contacts.pvd");
    CHECK_OK(rcdPvd_Write(path, contact_entries, 2, message, sizeof message));
    CHECK(count_in_file(path, "<DataSet ") == 2);

    /* Rewriting with more entries replaces the index as a whole (the
     * reader checks run at the end, on this version). */
    const rcdPvdEntry more[] = {{0.0, "contacts_0000.vtp"}, {0.5, "contacts_0001.vtp"}, {0.75, "contacts_empty.vtp"}};
    CHECK_OK(rcdPvd_Write(path, more, 3, message, sizeof message));
    snprintf(args, sizeof args, "pvd '%s' 0 0.5 0.75", path);
    python_check(batch, args);

    join(path, sizeof path, dir, "empty.pvd");
    CHECK_OK(rcdPvd_Write(path, NULL, 0, message, sizeof message));
    snprintf(args, sizeof args, "pvd '%s'", path);
    python_check(batch, args);

    join(path, sizeof path, dir, "bad.pvd");
    const rcdPvdEntry bad_time[] = {{NAN, "x.vtp"}};
    CHECK(rcdPvd_Write(path, bad_time, 1, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path));
    const rcdPvdEntry bad_name[] = {{0.0, "x\n.vtp"}};
    CHECK(rcdPvd_Write(path, bad_name, 1, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    const rcdPvdEntry no_name[] = {{0.0, NULL}};
    CHECK(rcdPvd_Write(path, no_name, 1, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdPvd_Write(path, NULL, 2, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(!file_exists(path));
}

static void test_failures(const char *dir, const Lattice *lat) {
    char path[512], message[MESSAGE_SIZE];
    join(path, sizeof path, dir, "nowhere/particles.vtp");
    CHECK(rcdVtk_WriteParticles(path, lat->disks, lat->disk_count, NULL, NULL, message, sizeof message) ==
          RCD_ERR_IO);
    CHECK(good_message(message, path) && strstr(message, "No such file") != NULL);
    CHECK(!file_exists(path));
    printf("missing folder: %s\n", message);

    join(path, sizeof path, dir, "nowhere/contacts.vtp");
    CHECK(rcdVtk_WriteContacts(path, lat->disks, lat->disk_count, lat->contacts, lat->contact_count, lat->box_width,
                               NULL, message, sizeof message) == RCD_ERR_IO);
    CHECK(good_message(message, path));
    join(path, sizeof path, dir, "nowhere/index.pvd");
    const rcdPvdEntry entry = {0.0, "a.vtp"};
    CHECK(rcdPvd_Write(path, &entry, 1, message, sizeof message) == RCD_ERR_IO);
    CHECK(good_message(message, path));

    /* The target is a folder: the rename fails and the temporary goes. */
    join(path, sizeof path, dir, "folder.vtp");
    CHECK(mkdir(path, 0755) == 0);
    CHECK(rcdVtk_WriteParticles(path, lat->disks, lat->disk_count, NULL, NULL, message, sizeof message) ==
          RCD_ERR_IO);
    CHECK(good_message(message, path));
    CHECK(no_temporaries(dir));

    /* Non-finite disk data is refused before any file is made. */
    rcdDiskState disks[3] = {lat->disks[0], lat->disks[1], lat->disks[2]};
    disks[1].velocity_y = INFINITY;
    join(path, sizeof path, dir, "nan.vtp");
    CHECK(rcdVtk_WriteParticles(path, disks, 3, NULL, NULL, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(good_message(message, path) && strstr(message, "disk 1") != NULL);
    disks[1] = lat->disks[1];
    const double displacement[3] = {0.0, NAN, 1.0};
    CHECK(rcdVtk_WriteParticles(path, disks, 3, NULL, displacement, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdVtk_WriteParticles(path, NULL, 3, NULL, NULL, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdVtk_WriteParticles(NULL, disks, 3, NULL, NULL, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(!file_exists(path));
    CHECK(no_temporaries(dir));
}

/* Numbers are written with a decimal point whatever LC_NUMERIC says. */
static void test_locale(const char *dir, const Lattice *lat, Batch *batch) {
    const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"};
    const char *found = NULL;
    for (size_t k = 0; k < sizeof names / sizeof names[0] && !found; k++)
        if (setlocale(LC_NUMERIC, names[k])) found = names[k];
    if (!found) {
        printf("notice: no comma-decimal locale installed, skipping the locale check\n");
        return;
    }
    char path[512], message[MESSAGE_SIZE], args[1024];
    join(path, sizeof path, dir, "particles_locale.vtp");
    CHECK_OK(rcdVtk_WriteParticles(path, lat->disks, lat->disk_count, NULL, NULL, message, sizeof message));
    setlocale(LC_NUMERIC, "C");
    snprintf(args, sizeof args, "particles '%s' %d radius,velocity,angle,angular_velocity P:radius:0:0=0.5", path,
             lat->disk_count);
    python_check(batch, args);
}

int main(void) {
    const char *base = getenv("TMPDIR");
    char dir[512];
    snprintf(dir, sizeof dir, "%s/rollcd_io_vtk_XXXXXX", base && base[0] ? base : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    Lattice *lat = malloc(sizeof *lat);
    Batch *batch = calloc(1, sizeof *batch);
    make_lattice(lat);
    test_particles(dir, lat, batch);
    test_contacts(dir, lat, batch);
    test_pvd(dir, lat, batch);
    test_failures(dir, lat);
    test_locale(dir, lat, batch);
    CHECK(no_temporaries(dir));
    run_python_checks(batch);
    free(batch);
    free(lat);

    char command[600];
    snprintf(command, sizeof command, "rm -rf '%s'", dir);
    if (run_command(command) != 0) fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_io_vtk");
}
