/* interface.s - an interface of the thesis's kind (section 3.3), built from
 * its blocks: a hierarchy of menus picks an object, two dials turn it, a
 * 2-D plot shows its height over time and a bar its speed.
 *
 * The menu "scene" is the top of the hierarchy; choosing "objects" in it
 * pushes the menu "objects" (ball, cylinder, arm) above it, and picking an
 * object pops back to "scene". The picked object hops up and down; the dials
 * "turn" and "tilt" give its rotation about z and x, in degrees. The data
 * viewing area plots its height over time, shows its vertical speed as a
 * vertical bar and names it in a text label.
 *
 * Run:  python -m script_addon samples/interface.s
 *       python -m script_addon samples/interface.s --set objects=cylinder --set turn=90
 *       python -m script_addon samples/interface.s --display vs100 --output out/ui/
 * Inside Blender: Run Script, play; the menus, dials, plot and bar are drawn
 * over the 3D Viewport: click "objects", then an object, turn the dials.
 *
 * Differences from the thesis, and why:
 * - The thesis describes the blocks, not a program that uses them; this one
 *   is written to show them together (docs/interface.md).
 * - It reads its menus by sampling, not with wait_selection, so that it also
 *   runs to its end in the terminal with no input.
 */

real obj = 0;            /* the object being moved: 0 ball, 1 cylinder, 2 arm */
real inobjects = 0;      /* 1 while the menu "objects" is pushed */
real h = 0;              /* its height */
real v = 0;              /* its vertical speed, units per frame */
string oname = "ball";   /* its Script name */

script ui()
        real turn, tilt, z, k;
{

        /* the menu hierarchy: scene > objects */
        if (selection("scene", "objects|motion") == 0 && !inobjects) {
                push_selection("objects");
                inobjects = 1;
        }
        k = selection("objects", "ball|cylinder|arm");
        if (k >= 0 && k != obj) {
                setobj(oname, "pz", 0);         /* the old object rests */
                obj = k;
                oname = "ball";
                if (obj == 1) oname = "cylinder";
                if (obj == 2) oname = "arm2";
        }
        if (k >= 0 && inobjects) {
                pop_selection();
                inobjects = 0;
        }

        /* the parameter-control area: two dials for the rotation */
        turn = dial("turn", 0, 360, 0);
        tilt = dial("tilt", -90, 90, 0);
        setobj(oname, "rz", turn * PI / 180);
        setobj(oname, "rx", tilt * PI / 180);

        /* the object hops: height over time */
        z = 3 * fabs(sin(t * PI / 24));
        v = z - h;
        h = z;
        setobj(oname, "pz", h);

        /* the data viewing area */
        textlabel("object", "%s", oname);
        plot("height", t, h);
        vbar("speed", fabs(v), 0, 0.5);

        cleardisplay();
        displayobj("ball"); displayobj("cylinder"); displayobj("arm2");
        flushdisplay();

        if (t == 96) stop;
}

ldobj("data/ball");
ldobj("data/cylinder");
ldobj("data/arm2");
setobj("ball", "px", -4);
setobj("arm2", "px", 4);
selection("scene", "objects|motion");
selection("objects", "ball|cylinder|arm");
push_selection("scene");
initdisplay();           /* --display regis or vs100 shows the areas too */
lookat(0, -20, 8, 0, 0, 1.5, 0);
play ui();
