/* hello.s - a first Script program: a function, a script and play.
 * Run:  python -m script_addon samples/hello.s
 */
function square(real x) { return x * x; }

script count(real n;)
{
    print("t=%g  t^2=%g\n", t, square(t));
    if (t == n - 1) stop;
}

print("Script says hello; counting to %d\n", 5);
play count(5);
print("done\n");
