"""Published normal gait: mean sagittal joint angles of young adults walking on a treadmill.

Source: Fukuchi CA, Fukuchi RK, Duarte M (2018). A public dataset of overground and treadmill walking
kinematics and kinetics in healthy individuals. PeerJ 6:e4640, https://doi.org/10.7717/peerj.4640;
data set https://doi.org/10.6084/m9.figshare.5722711 (CC BY 4.0). Files WBDSxxwalkT05ang.txt, subjects
01-24 (the young group), treadmill speed T05 (each subject's comfortable speed; mean 1.24 m/s, mean leg
length 0.878 m), barefoot. Each curve: 101 points over the stride, 0 % = heel strike of the side.

Processing (not the authors'): the Z (sagittal) component of each angle; per subject the mean of the
left and right side, each aligned at its own heel strike; then the mean over the 24 subjects. These
means are not computed here: the arrays below are copied, value for value, from a derived table of
these files made by another project (EXO-Forge-Studio, src/domain/data/gaitReference.json, "walk",
which documents that processing), under its licence (below), and spot-checked against the raw file of
subject 01 (e.g. knee at 12 %: right 17.27, left 14.28 deg; group mean 15.27 deg). Recomputing them
from the raw WBDS01-24walkT05ang.txt files (CC BY 4.0) would remove that dependency.

The derived table's licence, as it requires for copies of substantial portions:

    MIT License

    Copyright (c) 2026 EXO Forge Studio contributors

    Permission is hereby granted, free of charge, to any person obtaining a copy
    of this software and associated documentation files (the "Software"), to deal
    in the Software without restriction, including without limitation the rights
    to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
    copies of the Software, and to permit persons to whom the Software is
    furnished to do so, subject to the following conditions:

    The above copyright notice and this permission notice shall be included in all
    copies or substantial portions of the Software.

    THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
    IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
    FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
    AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
    LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
    OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
    SOFTWARE. Signs as in the data set: hip and knee
flexion positive, ankle dorsiflexion positive, foot angle (the foot segment against the horizontal)
toe-up positive, pelvis tilt anterior positive.
"""

PERCENT = list(range(101))

HIP_FLEXION_DEG = [
    29.86538, 29.77392, 29.63439, 29.43145, 29.18626, 28.94969, 28.77102, 28.65451, 28.53991, 28.32851,
    27.93277, 27.31213, 26.47987, 25.48744, 24.39982, 23.27442, 22.15038, 21.04874, 19.97764, 18.93768,
    17.924, 16.92642, 15.93035, 14.92023, 13.88467, 12.8205, 11.73404, 10.6393, 9.55374, 8.49327,
    7.46819, 6.48231, 5.535, 4.62437, 3.74897, 2.90789, 2.09968, 1.32077, 0.56495, -0.17585,
    -0.90969, -1.642, -2.37324, -3.09785, -3.80485, -4.48035, -5.1114, -5.68988, -6.21394, -6.68644,
    -7.11005, -7.4811, -7.78511, -7.99668, -8.08399, -8.01541, -7.76437, -7.31058, -6.64031, -5.74853,
    -4.64187, -3.33844, -1.86372, -0.24547, 1.4896, 3.31691, 5.21395, 7.15998, 9.13515, 11.11838,
    13.08498, 15.00645, 16.85319, 18.59905, 20.22605, 21.72734, 23.10662, 24.37482, 25.54529, 26.6294,
    27.63321, 28.55658, 29.39491, 30.1415, 30.78907, 31.33044, 31.75927, 32.07073, 32.26186, 32.33227,
    32.28532, 32.12993, 31.88219, 31.5659, 31.21135, 30.85279, 30.52512, 30.25818, 30.06777, 29.94666,
    29.86314]

KNEE_FLEXION_DEG = [
    0.70315, 1.88121, 3.23293, 4.51279, 5.6509, 6.79716, 8.15134, 9.75719, 11.47118, 13.07102,
    14.36871, 15.26534, 15.75747, 15.91039, 15.81654, 15.56125, 15.20704, 14.79291, 14.34054, 13.86105,
    13.35892, 12.83385, 12.28216, 11.69988, 11.08616, 10.44518, 9.78634, 9.12265, 8.46838, 7.83582,
    7.23333, 6.66502, 6.13251, 5.6374, 5.1825, 4.77147, 4.40752, 4.09218, 3.82552, 3.60751,
    3.43993, 3.32866, 3.28518, 3.3261, 3.4707, 3.73714, 4.13908, 4.68407, 5.37407, 6.20804,
    7.18551, 8.31058, 9.59581, 11.06451, 12.75044, 14.69307, 16.92871, 19.4797, 22.34662, 25.50479,
    28.90507, 32.4784, 36.14385, 39.81649, 43.41091, 46.84208, 50.02892, 52.90247, 55.41409, 57.53718,
    59.26274, 60.59218, 61.53049, 62.08284, 62.25539, 62.05692, 61.49905, 60.59506, 59.35852, 57.80222,
    55.93737, 53.77385, 51.32119, 48.58885, 45.58656, 42.32513, 38.81794, 35.08398, 31.15203, 27.06606,
    22.8907, 18.71474, 14.65056, 10.82824, 7.38602, 4.46029, 2.17717, 0.64048, -0.09093, -0.03411,
    0.69341]

ANKLE_DORSIFLEXION_DEG = [
    1.54833, 1.32441, 0.59297, -0.69413, -2.23009, -3.50312, -4.14747, -4.08732, -3.46631, -2.50958,
    -1.41558, -0.32018, 0.70192, 1.62393, 2.44763, 3.18646, 3.85505, 4.4646, 5.02271, 5.53456,
    6.00342, 6.43066, 6.81703, 7.16455, 7.47726, 7.76068, 8.02115, 8.26495, 8.49706, 8.72011,
    8.93504, 9.14284, 9.34614, 9.54972, 9.75913, 9.97786, 10.20541, 10.43762, 10.66831, 10.89105,
    11.09988, 11.28942, 11.45482, 11.5915, 11.69403, 11.7549, 11.76404, 11.70886, 11.57422, 11.3422,
    10.99114, 10.49322, 9.81222, 8.90435, 7.72401, 6.23221, 4.40566, 2.24707, -0.20032, -2.84074,
    -5.52856, -8.08411, -10.31655, -12.05185, -13.16051, -13.57987, -13.32825, -12.50257, -11.25568, -9.76104,
    -8.17419, -6.60511, -5.11269, -3.71624, -2.41224, -1.18957, -0.04069, 1.03292, 2.02167, 2.9125,
    3.69294, 4.35297, 4.88511, 5.28358, 5.54282, 5.65722, 5.62198, 5.43429, 5.09657, 4.62235,
    4.04112, 3.4, 2.76082, 2.18875, 1.73555, 1.42815, 1.26953, 1.24782, 1.33724, 1.47704,
    1.53828]

FOOT_ANGLE_DEG = [
    22.01844, 20.52752, 18.23926, 15.36871, 12.3251, 9.48866, 7.04981, 5.08302, 3.60131, 2.55435,
    1.84972, 1.38793, 1.0852, 0.88038, 0.73266, 0.61688, 0.51862, 0.42974, 0.34515, 0.26099,
    0.17397, 0.08142, -0.01853, -0.1267, -0.24279, -0.36574, -0.49454, -0.62939, -0.77253, -0.92822,
    -1.10126, -1.29475, -1.50896, -1.74145, -1.98837, -2.24737, -2.52001, -2.81158, -3.12925, -3.48045,
    -3.87247, -4.3129, -4.81008, -5.37352, -6.01416, -6.74467, -7.57957, -8.53478, -9.62753, -10.8771,
    -12.30709, -13.94869, -15.84368, -18.04526, -20.61452, -23.61253, -27.08987, -31.07339, -35.54659, -40.42673,
    -45.54961, -50.67244, -55.49516, -59.70294, -63.02975, -65.3189, -66.54824, -66.81183, -66.27491, -65.12149,
    -63.51118, -61.55526, -59.31903, -56.83601, -54.12404, -51.19641, -48.0683, -44.75977, -41.29527, -37.70255,
    -34.01132, -30.2503, -26.44475, -22.6157, -18.78103, -14.95724, -11.16022, -7.40691, -3.71607, -0.10681,
    3.40281, 6.79216, 10.02996, 13.06761, 15.83794, 18.25993, 20.24524, 21.70287, 22.54162, 22.67188,
    22.01421]

PELVIS_TILT_DEG = [
    10.9407, 10.86927, 10.7894, 10.70988, 10.63599, 10.56439, 10.48354, 10.38067, 10.24963, 10.09306,
    9.92014, 9.74346, 9.57621, 9.42965, 9.3113, 9.22449, 9.16939, 9.14473, 9.14938, 9.1823,
    9.24046, 9.31688, 9.40045, 9.4785, 9.5405, 9.58141, 9.60305, 9.61287, 9.62111, 9.63748,
    9.66859, 9.71716, 9.78317, 9.86546, 9.96266, 10.07339, 10.19606, 10.32819, 10.46567, 10.60262,
    10.73183, 10.84594, 10.93881, 11.00676, 11.04946, 11.06969, 11.0718, 11.05943, 11.03394, 10.9944,
    10.93958, 10.87066, 10.79255, 10.71221, 10.63448, 10.55805, 10.4745, 10.37277, 10.2458, 10.0944,
    9.92661, 9.75441, 9.5906, 9.44636, 9.32951, 9.24384, 9.18977, 9.16588, 9.17067, 9.20243,
    9.25763, 9.32942, 9.40766, 9.48086, 9.53943, 9.57883, 9.60078, 9.61216, 9.62229, 9.64015,
    9.67186, 9.71996, 9.78454, 9.86498, 9.96057, 10.07038, 10.19314, 10.32665, 10.46689, 10.60781,
    10.74171, 10.8603, 10.95632, 11.02531, 11.06681, 11.08414, 11.08273, 11.06731, 11.0396, 10.99804,
    10.94051]

for _name, _curve in list(globals().items()):
    if _name.endswith("_DEG"):
        assert len(_curve) == 101, _name
