layout(location = 1) out vec4 TexCoord0;
layout(location = 2) out vec3 lightDir;
layout(location = 3) out vec3 normal;

void tutorial_main()
{
	normal = normalize(gl.NormalMatrix * Normal);

	lightDir = normalize(vec3(gl.LightSource0.position));
	TexCoord0 = MultiTexCoord0;

	gl_Position = ftransform_gl();
}
