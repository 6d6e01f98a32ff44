// Follows the core rules: the no-heap scan must accept this object.
int add_saturated(int a, int b) { return (b > 0 && a > 2147483647 - b) ? 2147483647 : a + b; }
