layout(location = 1) in vec4 TexCoord0;
layout(location = 2) in vec3 lightDir;
layout(location = 3) in vec3 normal;

void main()
{
	vec3 ct,cf,c;
	vec4 texel;
	float intensity,at,af,a;

	intensity = max(dot(lightDir,normalize(normal)),0.0);

	cf = intensity * (gl.FrontMaterial.diffuse).rgb +
					gl.FrontMaterial.ambient.rgb;
	af = gl.FrontMaterial.diffuse.a;

	texel = texture(tex,TexCoord0.st);

	ct = texel.rgb;
	at = texel.a;

	c = cf * ct;
	a = af * at;

	float coef = smoothstep(1.0,0.2,intensity);
	c += coef *  vec3(texture(l3d,TexCoord0.st));

	FragColor = vec4(c, a);
}
