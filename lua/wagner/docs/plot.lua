-- Reference entries for wagner.plot (figures through gnuplot) and the result types' :plot.
return {
  { name = "wagner.plot.figure", sig = "fig = wagner.plot.figure{title =, rows =, cols =, width =, height =}",
    summary = "A figure: a grid of rows x cols panels (default 1 x 1), width x height pixels (800 x 600).",
    text = [[Add panels with fig:panel{}, series with panel:line / panel:points, labelled points with
panel:mark, then fig:save(path) or fig:show(). Pictures are made by gnuplot (Debian package
gnuplot-nox; gnuplot-qt or gnuplot-x11 also opens windows); wagner.plot.gnuplot names the program
(default "gnuplot").]] },
  { name = "Figure:panel", sig = "p = fig:panel{title =, xlabel =, ylabel =, logx =, logy =, key =, xrange = {a, b}, yrange = {a, b}}",
    summary = "Adds the next panel of the grid and returns it.",
    text = "key is gnuplot's placement of the legend (\"top left\", \"outside right top\", \"off\")." },
  { name = "Figure:save", sig = "path = fig:save(path)",
    summary = "Writes path .. \".dat\" (the data), path .. \".gp\" (the gnuplot script) and the picture path (.png, .svg or .pdf).",
    text = [[The data and the script are written first, through the checked atomic writer, so they are
there even when gnuplot is missing (the error then names the Debian package) or fails (the
error carries gnuplot's message). The data file has one block per series (columns x y, NaN for
a gap), in the order the script's plot commands read them (index 0, 1, ...).]] },
  { name = "Figure:script", sig = "data, script = fig:script(path, datafile)",
    summary = "The texts fig:save writes: the data and the gnuplot script that draws path from datafile.", text = "" },
  { name = "Figure:show", sig = "fig:show()",
    summary = "Opens a window when there is a display and an interactive gnuplot; otherwise saves a PNG in the temporary folder and prints its path.",
    text = "Returns the PNG's path, or nil when a window was opened." },
  { name = "Panel:line", sig = "p = p:line(x, y [, {label =, color =, dash = true, width =}])",
    summary = "A line through the points (x, y: lists or vectors of equal length; a NaN breaks the line).", text = "" },
  { name = "Panel:points", sig = "p = p:points(x, y [, {label =, color =, size =}])",
    summary = "Points at (x, y).", text = "" },
  { name = "Panel:mark", sig = "p = p:mark(x, y, text)",
    summary = "A point with a text label, such as a special point (LP, HB) or a flutter point.", text = "" },
  { name = "wagner.plot.vg", sig = "fig = wagner.plot.vg(r [, {modes =, g_range = {lo, hi}, title =}])",
    summary = "The V-g and V-f diagrams of a flutter result, every followed mode, flutter (F) and restabilisation (R) points marked.",
    text = "g_range defaults to the range of the data within [-1, 1] (g of a root that turns real grows without bound)." },
  { name = "wagner.plot.root_locus", sig = "fig = wagner.plot.root_locus(r [, {modes =, title =}])",
    summary = "The roots s = sigma + i omega of a p or p-k result along its path, one line per mode.", text = "" },
  { name = "wagner.plot.branch", sig = "fig = wagner.plot.branch(b or {b1, b2, ...} [, {state =, measure =, title =, xlabel =, ylabel =}])",
    summary = "A bifurcation diagram: the parameter against a state's amplitude; stable parts solid, unstable dashed, undecided as points; special points labelled as AUTO does.",
    text = [[state is a state's name or number (default 1); measure is "amp" (half the peak-to-peak over the
orbit, default), "max", "min" or "absmax" (for equilibria max = min = the state). Several
branches share one figure, each in its colour. EP points are not labelled.]] },
  { name = "wagner.plot.time", sig = "fig = wagner.plot.time(tr [, {states = {...}, title =}])",
    summary = "Time histories of a Trajectory, one panel per state (default the first).", text = "" },
  { name = "wagner.plot.phase", sig = "fig = wagner.plot.phase(tr, {x =, y =, title =})",
    summary = "A phase portrait of a Trajectory: state y against state x.", text = "" },
  { name = "FlutterResult:plot", sig = "fig = r:plot{kind = \"vg\"|\"root_locus\", file =, ...}",
    summary = "The V-g / V-f diagrams (or the root locus) of the result, saved to file when one is given.",
    text = "The other options go to wagner.plot.vg or wagner.plot.root_locus." },
}
