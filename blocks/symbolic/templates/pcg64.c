/* pcg64.c: the draws of numpy's PCG64 stream by index, for C code that calls pcg64_uniform
 * (blocks.symbolic.random; inserted verbatim before the generated functions).
 *
 * pcg64_uniform(seed, n) is the n-th double (0-based) that numpy.random.Generator(PCG64(seed)).random()
 * returns: the generator seeded as numpy seeds it (SeedSequence(seed) hashes the seed's 32-bit words
 * into four 64-bit words: the LCG's start and its stream), advanced n steps by jump-ahead, stepped once,
 * its 128-bit state mixed down by XSL-RR, and the top 53 bits scaled to [0, 1). A pure function of
 * (seed, n): no state is kept between calls, so any order of calls, any instance, gives the same bits.
 * seed and n arrive as doubles; their integer parts are used (seeds up to 2^53).
 * 128-bit arithmetic is written with two 64-bit halves (portable C99, no compiler extension).
 * end of template notes */
#include <stdint.h>

typedef struct { uint64_t hi, lo; } pcg64_u128;

static pcg64_u128 pcg64_mul(pcg64_u128 a, pcg64_u128 b)
{   /* the low 128 bits of a * b */
    const uint64_t a0 = a.lo & 0xffffffffu, a1 = a.lo >> 32, b0 = b.lo & 0xffffffffu, b1 = b.lo >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    pcg64_u128 r;
    r.lo = (mid << 32) | (p00 & 0xffffffffu);
    r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32) + a.hi * b.lo + a.lo * b.hi;
    return r;
}

static pcg64_u128 pcg64_add(pcg64_u128 a, pcg64_u128 b)
{
    pcg64_u128 r;
    r.lo = a.lo + b.lo;
    r.hi = a.hi + b.hi + (r.lo < a.lo);
    return r;
}

static const pcg64_u128 PCG64_MULT = {2549297995355413924u, 4865540595714422341u};

static uint32_t pcg64_hashmix(uint32_t value, uint32_t *hash_const)
{
    value ^= *hash_const;
    *hash_const *= 0x931e8875u;
    value *= *hash_const;
    return value ^ (value >> 16);
}

static uint32_t pcg64_mix(uint32_t x, uint32_t y)
{
    const uint32_t r = 0xca01f9ddu * x - 0x4973f715u * y;
    return r ^ (r >> 16);
}

/* numpy's SeedSequence(seed).generate_state(4, uint64) for a seed below 2^64; start and stream of the LCG */
static void pcg64_seed(uint64_t seed, pcg64_u128 *state, pcg64_u128 *inc)
{
    uint32_t entropy[2] = {(uint32_t)(seed & 0xffffffffu), (uint32_t)(seed >> 32)}, pool[4], words[8];
    const int n_entropy = entropy[1] ? 2 : 1;
    uint32_t hash_const = 0x43b0d7e5u;
    int i, j;
    for (i = 0; i < 4; i++)
        pool[i] = pcg64_hashmix(i < n_entropy ? entropy[i] : 0u, &hash_const);
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            if (i != j)
                pool[j] = pcg64_mix(pool[j], pcg64_hashmix(pool[i], &hash_const));
    hash_const = 0x8b51f9ddu;
    for (i = 0; i < 8; i++) {
        uint32_t v = pool[i % 4] ^ hash_const;
        hash_const *= 0x58f38dedu;
        v *= hash_const;
        words[i] = v ^ (v >> 16);
    }
    {   /* PCG64's set_seed: inc = (stream << 1) | 1; state = (0 * M + inc + start) * M + inc */
        const pcg64_u128 start = {words[0] | (uint64_t)words[1] << 32, words[2] | (uint64_t)words[3] << 32};
        const uint64_t s_hi = words[4] | (uint64_t)words[5] << 32, s_lo = words[6] | (uint64_t)words[7] << 32;
        inc->hi = (s_hi << 1) | (s_lo >> 63);
        inc->lo = (s_lo << 1) | 1u;
        *state = pcg64_add(pcg64_mul(pcg64_add(*inc, start), PCG64_MULT), *inc);
    }
}

static double pcg64_uniform(double seed, double n)
{
    pcg64_u128 state, inc, acc_mult = {0u, 1u}, acc_plus = {0u, 0u}, cur_mult = PCG64_MULT, cur_plus;
    const pcg64_u128 one = {0u, 1u};
    uint64_t delta = n > 0.0 ? (uint64_t)n : 0u, x;
    unsigned rot;
    pcg64_seed(seed > 0.0 ? (uint64_t)seed : 0u, &state, &inc);
    cur_plus = inc;
    while (delta) {  /* jump ahead delta steps (Brown's algorithm, as numpy's pcg64_advance) */
        if (delta & 1u) {
            acc_mult = pcg64_mul(acc_mult, cur_mult);
            acc_plus = pcg64_add(pcg64_mul(acc_plus, cur_mult), cur_plus);
        }
        cur_plus = pcg64_mul(pcg64_add(cur_mult, one), cur_plus);
        cur_mult = pcg64_mul(cur_mult, cur_mult);
        delta >>= 1;
    }
    state = pcg64_add(pcg64_mul(acc_mult, state), acc_plus);
    state = pcg64_add(pcg64_mul(state, PCG64_MULT), inc);  /* one step, then XSL-RR */
    x = state.hi ^ state.lo;
    rot = (unsigned)(state.hi >> 58);
    x = (x >> rot) | (x << ((64u - rot) & 63u));
    return (double)(x >> 11) * (1.0 / 9007199254740992.0);
}
