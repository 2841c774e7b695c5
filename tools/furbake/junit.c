/* junit.c — `furbake validate --junit`: the run as a JUnit XML report, the format CI
 * systems (Jenkins, GitLab, GitHub actions' test reporters) read and display.
 *
 *   <testsuites name="furbake validate" tests= failures= errors= skipped="0" time=>
 *     <testsuite name="furbake validate" (the same counts)>
 *       <testcase classname="furbake.validate" name="MESH" time="S">
 *         <failure type="CODE" message="CODE: text">...</failure>   one per error finding
 *         <error type="RESULT" message="...">...</error>            the mesh could not be read
 *         <system-out>warning CODE: text ...</system-out>          the warnings
 *
 * One testcase per mesh or asset; `failures` counts the testcases with a failure (a mesh
 * with three failing checks is one failed test), `errors` those that could not be read.
 * Text is cleaned to UTF-8 and to the characters XML 1.0 allows, then escaped. */
#define _POSIX_C_SOURCE 200809L
#include "junit.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

struct cli_junit {
    char *text; /* the testcases so far */
    size_t len, cap;
    int oom;
    size_t tests, failures, errors;
    double seconds;
};

cli_junit *cli_junit_new(void)
{
    return calloc(1, sizeof(cli_junit));
}

void cli_junit_free(cli_junit *j)
{
    if (j)
        free(j->text);
    free(j);
}

static void put_n(cli_junit *j, const char *s, size_t n)
{
    if (j->oom)
        return;
    if (j->len + n + 1 > j->cap) {
        size_t cap = j->cap ? j->cap : 4096;
        while (cap < j->len + n + 1)
            cap *= 2;
        char *t = realloc(j->text, cap);
        if (!t) {
            j->oom = 1;
            return;
        }
        j->text = t;
        j->cap = cap;
    }
    memcpy(j->text + j->len, s, n);
    j->len += n;
    j->text[j->len] = 0;
}

static void put(cli_junit *j, const char *s)
{
    put_n(j, s, strlen(s));
}

static void putf(cli_junit *j, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void putf(cli_junit *j, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n > 0)
        put_n(j, buf, (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1);
}

/* s escaped for an attribute value or element text: cleaned to UTF-8 first; the C0
 * controls XML 1.0 does not allow (all but TAB, LF, CR) become U+FFFD; in attributes
 * TAB, LF and CR are written as character references, so a reader keeps them. */
static void put_escaped(cli_junit *j, const char *s, int attribute)
{
    char *clean = cli_utf8_clean(s ? s : "");
    if (!clean) {
        j->oom = 1;
        return;
    }
    for (const unsigned char *p = (const unsigned char *)clean; *p; p++) {
        switch (*p) {
        case '&': put(j, "&amp;"); break;
        case '<': put(j, "&lt;"); break;
        case '>': put(j, "&gt;"); break;
        case '"': put(j, "&quot;"); break;
        case '\'': put(j, "&apos;"); break;
        case '\t': put(j, attribute ? "&#9;" : "\t"); break;
        case '\n': put(j, attribute ? "&#10;" : "\n"); break;
        case '\r': put(j, "&#13;"); break;
        default:
            if (*p < 0x20)
                put(j, "\xEF\xBF\xBD");
            else
                put_n(j, (const char *)p, 1);
        }
    }
    free(clean);
}

static void open_case(cli_junit *j, const char *name, double seconds)
{
    put(j, "    <testcase classname=\"furbake.validate\" name=\"");
    put_escaped(j, name, 1);
    putf(j, "\" time=\"%.6f\">\n", seconds);
    j->tests++;
    j->seconds += seconds;
}

/* <failure> or <error> with its type, "CODE: text" as message and text as body. */
static void put_problem(cli_junit *j, const char *element, const char *type, const char *text)
{
    putf(j, "      <%s type=\"", element);
    put_escaped(j, type, 1);
    put(j, "\" message=\"");
    put_escaped(j, type, 1);
    put(j, ": ");
    put_escaped(j, text, 1);
    put(j, "\">");
    put_escaped(j, text, 0);
    putf(j, "</%s>\n", element);
}

int cli_junit_report(cli_junit *j, const char *name, const bake_report *r, double seconds)
{
    open_case(j, name, seconds);
    int warnings = 0;
    for (uint32_t i = 0; i < r->finding_count; i++) {
        const bake_finding *f = &r->findings[i];
        if (f->severity == BAKE_SEVERITY_ERROR)
            put_problem(j, "failure", bake_check_code(f->check), f->message);
        warnings += f->severity == BAKE_SEVERITY_WARNING;
    }
    if (warnings) {
        put(j, "      <system-out>");
        for (uint32_t i = 0; i < r->finding_count; i++) {
            const bake_finding *f = &r->findings[i];
            if (f->severity != BAKE_SEVERITY_WARNING)
                continue;
            put(j, "warning ");
            put_escaped(j, bake_check_code(f->check), 0);
            put(j, ": ");
            put_escaped(j, f->message, 0);
            put(j, "\n");
        }
        put(j, "</system-out>\n");
    }
    put(j, "    </testcase>\n");
    j->failures += r->failed != 0;
    return j->oom ? -1 : 0;
}

int cli_junit_problem(cli_junit *j, const char *name, int failure, const char *type, const char *message,
                      double seconds)
{
    open_case(j, name, seconds);
    put_problem(j, failure ? "failure" : "error", type, message);
    put(j, "    </testcase>\n");
    if (failure)
        j->failures++;
    else
        j->errors++;
    return j->oom ? -1 : 0;
}

int cli_junit_write(cli_junit *j, const char *path, bake_error *err)
{
    char counts[256];
    snprintf(counts, sizeof counts, "tests=\"%zu\" failures=\"%zu\" errors=\"%zu\" skipped=\"0\" time=\"%.6f\"",
             j->tests, j->failures, j->errors, j->seconds);
    cli_junit doc = {0};
    put(&doc, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    putf(&doc, "<testsuites name=\"furbake validate\" %s>\n", counts);
    putf(&doc, "  <testsuite name=\"furbake validate\" %s>\n", counts);
    if (j->text)
        put_n(&doc, j->text, j->len);
    put(&doc, "  </testsuite>\n</testsuites>");
    int rc;
    if (doc.oom || j->oom) {
        cli_error(err, BAKE_ERR_NOMEM, "%s: out of memory", path);
        rc = -1;
    } else
        rc = cli_write_text(path, doc.text, err);
    free(doc.text);
    return rc;
}
