/* Float code nobody calls: a root-based check passes over it, --whole-image
   must still reject the image (the helper is linked in). */
__attribute__((noinline)) float unused_float(float x) { return x / 3.0f; }
