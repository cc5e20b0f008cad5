/* Generator of cfmt_table.txt: glibc printf output for a fixed set of doubles.
 *
 * Re-bless (only if the value set changes):
 *   gcc -O0 -o /tmp/cfmt_table cfmt_table.c && /tmp/cfmt_table > cfmt_table.txt
 *
 * One line per value, fields separated by a TAB:
 *   bits (16 hex digits)  %g  %.1g  %.3g  %.10g  %.17g  %f (or "-" when |v| >= 1e20)
 */
#include <stdio.h>
#include <stdint.h>
#include <string.h>
#include <math.h>

static uint64_t state = 0x2545F4914F6CDD1DULL;
static uint64_t next(void) { /* xorshift64* */
    state ^= state >> 12; state ^= state << 25; state ^= state >> 27;
    return state * 2685821657736338717ULL;
}

static void row(double v) {
    uint64_t bits; memcpy(&bits, &v, 8);
    printf("%016llx\t%g\t%.1g\t%.3g\t%.10g\t%.17g\t", (unsigned long long)bits, v, v, v, v, v);
    if (isfinite(v) && fabs(v) < 1e20) printf("%f\n", v); else printf("-\n");
}

int main(void) {
    static const double fixed[] = {
        0.0, -0.0, 1.0, -1.0, 843.2, 1000.05, 1234567.0, 0.0001, 0.00001, 3.78146, 100.0,
        -0.965477, 10.9952, 3.141592653589793, 1.5708, 0.1, 0.5, 1.5, 2.5, 0.125, 0.25,
        999999.0, 999999.4, 999999.5, 999999.6, 9999995.0, 99999.95, 0.00009999995,
        0.000099999949, 1e-4, 9.99999e-5, 1e5, 1e6, 123456.0, 1234565.0, 1234575.0, 1e21,
        1e22, 1e100, 1e-100, 1e300, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
        0.3, 0.7, 7.9, 8.1, 11.9, 12.1, 9.9, 10.1, 0.6, 2.1, 42.1, -177.0, 405.4, 843.5, 845.5,
        -0.66384, -27.0354, 3.06979, 5.32654, 10.6234, 0.15, 0.13, -0.05, 0.05, 1e-5, 1e-6,
        -1e-7, 0.000123456789, 123.456789, 99.99995, 9.999995, 0.9999995, 4294967295.0,
        -2147483648.0, 1.0 / 3.0, 2.0 / 3.0, 100000.5, 0.0005, 0.00050000000000000001,
    };
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) row(fixed[i]);
    row(INFINITY); row(-INFINITY);
    { volatile double z = 0.0; row(z / z); row(-(z / z)); }
    /* Exact decimal ties at every magnitude for the 6-digit rounding. */
    for (int e = -8; e <= 8; e++)
        for (int k = 0; k < 20; k++) {
            double m = 100000.5 + 37.0 * k;
            row(m * pow(10.0, e - 5)); row(-m * pow(10.0, e - 5));
        }
    /* Values of the simulator's kind: tenths, integers, thousandths. */
    for (int k = -3000; k <= 3000; k += 7) { row(k / 10.0); row(k / 1000.0); row(k * 1.0); }
    /* Random bit patterns (all magnitudes) and random values in [-1000, 1000]. */
    for (int i = 0; i < 1500; i++) {
        uint64_t b = next(); double v; memcpy(&v, &b, 8);
        if (isnan(v)) continue;
        row(v);
    }
    for (int i = 0; i < 1500; i++) {
        double u = (double)(next() >> 11) / 9007199254740992.0;
        row((u - 0.5) * 2000.0);
    }
    return 0;
}
