/* port/posix/canlog.c: candump -L lines and compact frames, parse and format, every error;
 * formatted lines are also fed to can-utils' own log2long (when installed) by the canlog_log2long
 * test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "canlog.h"

static void test_parse_example(void **state)
{
    (void)state;
    rattle_canlog_rec_t r;
    assert_int_equal(rattle_canlog_parse("(1700000000.123456) vcan0 123#DEADBEEF", &r), RATTLE_OK);
    assert_int_equal(r.sec, 1700000000);
    assert_int_equal(r.usec, 123456);
    assert_string_equal(r.iface, "vcan0");
    assert_false(r.extended);
    assert_int_equal(r.frame.id, 0x123);
    assert_int_equal(r.frame.len, 4);
    const uint8_t want[4] = {0xDE, 0xAD, 0xBE, 0xEF};
    assert_memory_equal(r.frame.data, want, 4);
    /* line end, CRLF, direction flag, lowercase hex, dots, empty payload, extended ID */
    assert_int_equal(rattle_canlog_parse("(0.000001) can0 7FF#\n", &r), RATTLE_OK);
    assert_int_equal(r.frame.len, 0);
    assert_int_equal(r.frame.id, 0x7FF);
    assert_int_equal(rattle_canlog_parse("(5.000000) can1 0c0#0a.0b.0C\r\n", &r), RATTLE_OK);
    assert_int_equal(r.frame.len, 3);
    assert_int_equal(r.frame.data[2], 0x0C);
    assert_int_equal(rattle_canlog_parse("(5.000000) can1 3C0#0102030405060708 R", &r), RATTLE_OK);
    assert_int_equal(r.frame.len, 8);
    assert_int_equal(rattle_canlog_parse("(5.000000) can1 1FFFFFFF#01 T\n", &r), RATTLE_OK);
    assert_true(r.extended);
    assert_int_equal(r.frame.id, 0x1FFFFFFF);
}

static void test_parse_errors(void **state)
{
    (void)state;
    const char *bad[] = {
        "",                                               /* empty */
        "1700000000.123456) vcan0 123#00",                /* no '(' */
        "(1700000000.12345) vcan0 123#00",                /* 5 fraction digits */
        "(1700000000.1234567) vcan0 123#00",              /* 7 fraction digits */
        "(.123456) vcan0 123#00",                         /* no seconds */
        "(1700000000.123456)vcan0 123#00",                /* no space */
        "(1700000000.123456) vcan0",                      /* no frame */
        "(1700000000.123456)  123#00",                    /* empty iface */
        "(1700000000.123456) averyveryverylongif 123#00", /* iface > 15 */
        "(1700000000.123456) vcan0 12#00",                /* 2 ID digits */
        "(1700000000.123456) vcan0 1234#00",              /* 4 ID digits */
        "(1700000000.123456) vcan0 800#00",               /* > 0x7FF with 3 digits */
        "(1700000000.123456) vcan0 20000000#00",          /* > 29 bits */
        "(1700000000.123456) vcan0 12G#00",               /* not hex */
        "(1700000000.123456) vcan0 123#0",                /* odd digits */
        "(1700000000.123456) vcan0 123#R",                /* remote frame */
        "(1700000000.123456) vcan0 123##1DEAD",           /* CAN FD */
        "(1700000000.123456) vcan0 123#.00",              /* leading dot */
        "(1700000000.123456) vcan0 123#00 X",             /* unknown flag */
        "(1700000000.123456) vcan0 123#00 RR",            /* flag too long */
        "(1700000000.123456) vcan0 123DEAD",              /* no '#' */
        "(1234567890123456789.000000) vcan0 123#00",      /* seconds overflow */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        rattle_canlog_rec_t r;
        r.frame.len = 5;
        rattle_err_t e = rattle_canlog_parse(bad[i], &r);
        if (e != RATTLE_ERR_PARSE) {
            fail_msg("'%s' gave %s", bad[i], rattle_err_str(e));
        }
        assert_int_equal(r.frame.len, 0); /* zeroed */
    }
    rattle_canlog_rec_t r;
    assert_int_equal(rattle_canlog_parse("(1.000000) vcan0 123#000102030405060708", &r),
                     RATTLE_ERR_LENGTH);
    assert_int_equal(rattle_canlog_parse(NULL, &r), RATTLE_ERR_NULL);
    assert_int_equal(rattle_canlog_parse("(1.000000) vcan0 123#00", NULL), RATTLE_ERR_NULL);
    rattle_can_frame_t f;
    assert_int_equal(rattle_canlog_parse_frame("0C0#0011", &f, NULL), RATTLE_OK);
    assert_int_equal(f.id, 0xC0);
    assert_int_equal(rattle_canlog_parse_frame("0C0#00112", &f, NULL), RATTLE_ERR_PARSE);
    assert_int_equal(rattle_canlog_parse_frame(NULL, &f, NULL), RATTLE_ERR_NULL);
    assert_int_equal(rattle_canlog_parse_frame("0C0#00", NULL, NULL), RATTLE_ERR_NULL);
}

static uint64_t rs = 0x1234567887654321ull;
static uint32_t rnd(void)
{
    rs ^= rs << 13;
    rs ^= rs >> 7;
    rs ^= rs << 17;
    return (uint32_t)rs;
}

static void test_roundtrip(void **state)
{
    (void)state;
    for (int n = 0; n < 100000; n++) {
        rattle_canlog_rec_t a;
        memset(&a, 0, sizeof a);
        a.sec = (int64_t)rnd() * 4;
        a.usec = rnd() % 1000000u;
        snprintf(a.iface, sizeof a.iface, "%s%u", (rnd() & 1u) ? "vcan" : "can", rnd() % 100u);
        a.extended = (rnd() % 4u) == 0u;
        a.frame.id = a.extended ? rnd() & RATTLE_CANLOG_EFF_MASK : rnd() & RATTLE_CAN_SFF_MASK;
        a.frame.len = (uint8_t)(rnd() % 9u);
        for (unsigned i = 0; i < a.frame.len; i++) {
            a.frame.data[i] = (uint8_t)rnd();
        }
        char line[RATTLE_CANLOG_LINE_MAX];
        int len = rattle_canlog_format(&a, line, sizeof line);
        assert_true(len > 0);
        assert_int_equal((size_t)len, strlen(line));
        rattle_canlog_rec_t b;
        assert_int_equal(rattle_canlog_parse(line, &b), RATTLE_OK);
        assert_int_equal(b.sec, a.sec);
        assert_int_equal(b.usec, a.usec);
        assert_string_equal(b.iface, a.iface);
        assert_int_equal(b.extended, a.extended);
        assert_int_equal(b.frame.id, a.frame.id);
        assert_int_equal(b.frame.len, a.frame.len);
        assert_memory_equal(b.frame.data, a.frame.data, a.frame.len);
    }
}

static void test_format_exact_and_errors(void **state)
{
    (void)state;
    rattle_canlog_rec_t r;
    memset(&r, 0, sizeof r);
    r.sec = 1700000000;
    r.usec = 42;
    strcpy(r.iface, "vcan0");
    r.frame.id = 0x0C0;
    r.frame.len = 4;
    memcpy(r.frame.data, "\xDE\xAD\xBE\xEF", 4);
    char buf[RATTLE_CANLOG_LINE_MAX];
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), 39);
    assert_string_equal(buf, "(1700000000.000042) vcan0 0C0#DEADBEEF\n");
    assert_int_equal(rattle_canlog_format(&r, buf, 39), RATTLE_ERR_CAPACITY);
    assert_int_equal(rattle_canlog_format(&r, buf, 40), 39);
    assert_int_equal(rattle_canlog_format_frame(&r.frame, false, buf, sizeof buf), 12);
    assert_string_equal(buf, "0C0#DEADBEEF");
    assert_int_equal(rattle_canlog_format_frame(&r.frame, true, buf, sizeof buf), 17);
    assert_string_equal(buf, "000000C0#DEADBEEF");
    assert_int_equal(rattle_canlog_format_frame(&r.frame, false, buf, 12), RATTLE_ERR_CAPACITY);
    r.frame.len = 9;
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_LENGTH);
    r.frame.len = 8;
    r.frame.id = 0x800;
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_ABOVE_MAX);
    r.frame.id = 0x7FF;
    r.usec = 1000000;
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_ABOVE_MAX);
    r.usec = 0;
    r.sec = -1;
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_ABOVE_MAX);
    r.sec = 0;
    r.iface[0] = '\0';
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_PARSE);
    memset(r.iface, 'x', sizeof r.iface); /* not terminated */
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_PARSE);
    strcpy(r.iface, "a b");
    assert_int_equal(rattle_canlog_format(&r, buf, sizeof buf), RATTLE_ERR_PARSE);
    assert_int_equal(rattle_canlog_format(NULL, buf, sizeof buf), RATTLE_ERR_NULL);
    assert_int_equal(rattle_canlog_format_frame(NULL, false, buf, sizeof buf), RATTLE_ERR_NULL);
}

/* Writes a log for the canlog_log2long test (argv[1] = path) after the unit tests. */
static int write_log(const char *path)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return 1;
    }
    for (unsigned n = 0; n < 200; n++) {
        rattle_canlog_rec_t r;
        memset(&r, 0, sizeof r);
        r.sec = 1700000000 + n;
        r.usec = n * 4999u;
        strcpy(r.iface, "vcan0");
        r.extended = n % 5u == 0u;
        r.frame.id = r.extended ? 0x18DAF100u + n : 0x0C0u + n;
        r.frame.len = (uint8_t)(n % 9u);
        for (unsigned i = 0; i < r.frame.len; i++) {
            r.frame.data[i] = (uint8_t)(n * 7u + i);
        }
        char line[RATTLE_CANLOG_LINE_MAX];
        if (rattle_canlog_format(&r, line, sizeof line) < 0) {
            fclose(f);
            return 1;
        }
        fputs(line, f);
    }
    return fclose(f) != 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--write-log") == 0) {
        return write_log(argv[2]);
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_example),
        cmocka_unit_test(test_parse_errors),
        cmocka_unit_test(test_roundtrip),
        cmocka_unit_test(test_format_exact_and_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
